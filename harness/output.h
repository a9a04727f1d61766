// Result files: written whole or not at all, where the user expects them.
#pragma once

#include <string>
#include <vector>

#include "harness/metrics.h"

namespace mpc {

// Writes content to path + ".tmp", then renames it over path, so no reader
// (or crashed run) ever leaves half a file. Creates missing parent
// directories. Throws std::runtime_error naming the file.
void writeFileAtomically(const std::string& path, const std::string& content);

// The time series of a run, one row per cycle, columns as configs/README.md lists them.
std::string timeSeriesCsv(const std::vector<CycleRecord>& cycles);

// results/latest/<config file's stem><suffix>.json, relative to the working directory.
std::string defaultOutputPath(const std::string& config_path, const std::string& suffix = "");

// The CSV beside a metrics file: the same name with extension .csv.
std::string timeSeriesPath(const std::string& metrics_path);

}  // namespace mpc
