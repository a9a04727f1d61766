// The mpcbench subcommands as functions, so tests run exactly what the CLI
// runs. Each throws InputError on bad input before anything is written, and
// std::runtime_error when a result cannot be produced or written.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/loop/soak.h"

namespace mpc {

struct RunOutput {
  std::string metrics_path, time_series_path;
  nlohmann::json metrics;
};

// mpcbench run: one closed-loop run, metrics to out (default
// results/latest/<config stem>.json) and the time series beside it (.csv).
RunOutput runCommand(const std::string& config_path, const std::vector<std::string>& overrides,
                     const std::string& out, bool progress);

// One line for the terminal: status, tracking rms, solve time, files written.
std::string runSummary(const RunOutput& run);

// mpcbench solve: one OCP solve per solver (all registered ones when solvers
// is empty), to out (default results/latest/<config stem>-solve.json).
// Returns the path written.
std::string solveCommand(const std::string& config_path, const std::vector<std::string>& solvers,
                         const std::vector<std::string>& overrides, const std::string& out);

// mpcbench soak (harness/loop/soak.h): the samples to out (JSON); returns a
// line for the terminal.
std::string soakCommand(const std::string& config_path, std::vector<std::string> overrides,
                        const std::string& out, const SoakOptions& options);

// mpcbench list: solvers, scenarios, dynamics providers and models, one kind a line.
std::string listText();

// mpcbench list --json: {"solvers": [{"name", "roles"}], "scenarios", "tasks",
// "providers", "cost_terms", "constraint_families", "models", "result_kinds":
// {kind: schema}}, from the registries themselves (the Python scripts and
// the figures take their names from here or from the result files).
nlohmann::json listJson();

// mpcbench list --markdown NAME: the table of configs/README.md's block NAME
// (<!-- NAME:begin -->), generated from the table it documents: config-keys
// (the config's field tables), solver-params (the solvers'), cost-terms,
// constraint-families and tasks (the registries). Throws InputError naming --markdown
// on another name.
std::string readmeTable(const std::string& name);
// Their names.
std::vector<std::string> readmeTableNames();

}  // namespace mpc
