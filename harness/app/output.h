// Result files: written whole or not at all, where the user expects them.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "harness/loop/metrics.h"

namespace mpc {

// Every result file says what it is: "kind" (run: mpcbench run's metrics,
// solve: mpcbench solve's study, soak: mpcbench soak's samples) and "schema",
// its layout's version, raised whenever a reader would misread the old one.
// The Python readers (harness/orchestration/results.py) check both.
const std::pair<const char*, int> kResultSchemas[] = {{"run", 1}, {"solve", 1}, {"soak", 1}};

// doc with its "kind" and "schema" set; throws std::logic_error for a kind
// not in kResultSchemas.
nlohmann::json& stampResult(nlohmann::json& doc, const std::string& kind);

// The kind and schema of a result file read back: throws InputError
// "WHAT PATH: KEY: ..." unless doc is an object of that kind and schema.
void checkResult(const nlohmann::json& doc, const std::string& kind, const std::string& path,
                 const std::string& what);

struct OutputFile {
  std::string path, content;
};

// Writes each file's content to a new temporary beside it (path + ".tmp." +
// the process id), then renames them over their paths in order, so no reader
// (or crashed run) ever sees half a file. Creates
// missing parent directories. On a failure it removes what it wrote (its
// .tmp files, and the files it had renamed into place, so a file one of
// those replaced is gone too) and leaves the paths it had not reached as they
// were; throws std::runtime_error naming the file and why.
void writeFilesAtomically(const std::vector<OutputFile>& files);

// Throws InputError unless path is absent or a regular file: renaming over a
// directory fails late, and over a link or a device (--out /dev/null as
// root) replaces it.
void checkOutputPath(const std::string& path, const std::string& what);

// The time series of a run, one row per cycle, columns as configs/README.md
// lists them: a <name>_cost column for each of the OCP's terms (sorted by
// name, as the metrics' keys are, so that they do not depend on the list's
// order), nv applied-torque columns, then nv joint-position columns at the end.
std::string timeSeriesCsv(const std::vector<CycleRecord>& cycles, const std::vector<Cost>& terms,
                          const std::vector<double>& torques_nm,
                          const std::vector<double>& positions_rad, int nv);

// results/latest/<config file's stem><suffix>.json, relative to the working directory.
std::string defaultOutputPath(const std::string& config_path, const std::string& suffix = "");

// The CSV beside a metrics file: the same name with extension .csv.
std::string timeSeriesPath(const std::string& metrics_path);

}  // namespace mpc
