#include "harness/commands.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "harness/closed_loop.h"
#include "harness/config.h"
#include "harness/open_loop.h"
#include "harness/output.h"
#include "harness/tasks/registry.h"
#include "problems/costs/terms.h"
#include "solvers/registry.h"

namespace mpc {

RunOutput runCommand(const std::string& config_path, const std::vector<std::string>& overrides,
                     const std::string& out, bool progress) {
  RunOutput result;
  result.metrics_path = out.empty() ? defaultOutputPath(config_path) : out;
  result.time_series_path = timeSeriesPath(result.metrics_path);
  // The metrics file and its CSV must not share a name.
  if (std::filesystem::path(result.metrics_path).extension() == ".csv")
    throw InputError("--out " + out + ": must not end in .csv (the time series takes that name)");
  checkOutputPath(result.metrics_path, "--out");
  checkOutputPath(result.time_series_path, "--out's time series");
  const Config config = loadConfig(config_path, overrides);
  if (progress && config.solver.budget.mode == BudgetMode::WallClock)
    std::fprintf(stderr,
                 "mpcbench: wall_clock mode: each cycle's solve also stops after "
                 "solver.budget.iterations = %d iterations (raise it to let the deadline decide)\n",
                 config.solver.budget.iterations);
  RunOptions options;
  options.progress = progress;
  RunResult run = runClosedLoop(config, options);
  run.metrics["time_series"] = std::filesystem::path(result.time_series_path).filename().string();
  // The CSV first: a metrics file that exists always has its time series.
  writeFilesAtomically({{result.time_series_path,
                         timeSeriesCsv(run.cycles, config.ocp.costs, run.torques_nm,
                                       run.positions_rad, config.arm->nv())},
                        {result.metrics_path, run.metrics.dump(2) + "\n"}});
  result.metrics = std::move(run.metrics);
  return result;
}

std::string runSummary(const RunOutput& run) {
  const nlohmann::json& m = run.metrics;
  auto show = [](const nlohmann::json& v) {
    if (!v.is_number()) return std::string("n/a");
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.4g", v.get<double>());
    return std::string(buffer);
  };
  std::string line = m["scenario"].get<std::string>() + "/" + m["solver"].get<std::string>() +
                     ": " + m["status"].get<std::string>();
  if (m.contains("diverged_at_cycle"))
    line += " at cycle " + std::to_string(m["diverged_at_cycle"].get<long>());
  return line + ", tracking rms " + show(m["tracking_error_mm"]["rms"]) + " mm, solve mean " +
         show(m["solve_time_us"]["mean"]) + " us, wall " + show(m["wall_time_s"]) + " s -> " +
         run.metrics_path + " (+ .csv)";
}

std::string solveCommand(const std::string& config_path, const std::vector<std::string>& solvers,
                         const std::vector<std::string>& overrides, const std::string& out) {
  const std::string path = out.empty() ? defaultOutputPath(config_path, "-solve") : out;
  checkOutputPath(path, "--out");
  const Config config = loadConfig(config_path, overrides);
  const nlohmann::json result = compareSolvers(config, solvers.empty() ? solverNames() : solvers);
  writeFilesAtomically({{path, result.dump(2) + "\n"}});
  return path;
}

std::string listText() {
  std::string text = "solvers:";
  for (const auto& n : solverNames()) text += " " + n;
  text += "\nscenarios:";
  for (const char* n : kScenarioNames) text += std::string(" ") + n;
  text += "\ntasks:";
  for (const auto& n : taskTypeNames()) text += " " + n;
  text += "\nproviders:";
  for (const char* n : kDynamicsProviderNames) text += std::string(" ") + n;
  text += "\ncost terms (ocp.costs[].type):";
  for (const auto& n : termTypes().names()) text += " " + n;
  // The models are the files themselves, so a model added there is listed
  // without a name table to keep in step (a config names one by path).
  std::vector<std::string> models;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(MPC_SOURCE_DIR) + "/problems/models"))
    if (entry.path().extension() == ".xml") models.push_back(entry.path().stem().string());
  std::sort(models.begin(), models.end());
  text += "\nmodels:";
  for (const auto& n : models) text += " " + n;
  return text + "\n";
}

}  // namespace mpc
