#include "harness/app/commands.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <utility>

#include "harness/loop/assembly.h"
#include "harness/loop/closed_loop.h"
#include "harness/app/config.h"
#include "harness/loop/open_loop.h"
#include "harness/loop/soak.h"
#include "harness/app/output.h"
#include "harness/loop/tasks/registry.h"
#include "problems/constraints/constraint_set.h"
#include "problems/costs/terms.h"
#include "problems/dynamics.h"
#include "solvers/parameter_table.h"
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
  const Assembly assembly = assemble(config);
  RunResult run = runClosedLoop(config, assembly, options);
  run.metrics["config"] = toJson(config);
  run.metrics["time_series"] = std::filesystem::path(result.time_series_path).filename().string();
  run.metrics["solver_roles"] = solverRoles(config.solver.name);
  stampResult(run.metrics, "run");
  // The CSV first: a metrics file that exists always has its time series.
  writeFilesAtomically({{result.time_series_path,
                         timeSeriesCsv(run.cycles, config.ocp.costs, run.torques_nm,
                                       run.positions_rad, assembly.arm->nv())},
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
  std::string line = m["run_label"].get<std::string>() + ": " + m["status"].get<std::string>();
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
  nlohmann::json result =
      compareSolvers(config, assemble(config), solvers.empty() ? solverNames() : solvers);
  result["config"] = toJson(config);
  writeFilesAtomically({{path, stampResult(result, "solve").dump(2) + "\n"}});
  return path;
}

namespace {
// The models are the files themselves, so a model added there is listed
// without a name table to keep in step (a config names one by path).
std::vector<std::string> modelNames() {
  std::vector<std::string> models;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(MPC_SOURCE_DIR) + "/problems/models"))
    if (entry.path().extension() == ".xml") models.push_back(entry.path().stem().string());
  std::sort(models.begin(), models.end());
  return models;
}

// Each type an ocp.costs entry can name, with the name its term takes
// unless the entry gives one (the name the metrics and the CSV use).
nlohmann::json costTermsJson() {
  nlohmann::json terms = nlohmann::json::array();
  for (const TermType& t : termTypes().entries())
    terms.push_back({{"type", t.name},
                     {"default_name", t.default_name},
                     {"residual", t.residual},
                     {"keys", t.keys}});
  return terms;
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += " " + n;
  return text;
}
}  // namespace

namespace {
// configs/README.md's generated blocks, by name.
const std::vector<std::pair<std::string, std::string (*)()>>& readmeTables() {
  static const std::vector<std::pair<std::string, std::string (*)()>> tables = {
      {"config-keys", configKeyTable},
      {"solver-params", solverParameterTable},
      {"cost-terms", termTypeTable},
      {"constraint-families", constraintTypeTable},
      {"tasks", taskTypeTable}};
  return tables;
}
}  // namespace

std::vector<std::string> readmeTableNames() {
  std::vector<std::string> names;
  for (const auto& entry : readmeTables()) names.push_back(entry.first);
  return names;
}

std::string readmeTable(const std::string& name) {
  for (const auto& [table_name, table] : readmeTables())
    if (table_name == name) return table();
  throw InputError("--markdown: no table '" + name + "' (one of" + joined(readmeTableNames()) +
                   ")");
}

nlohmann::json listJson() {
  nlohmann::json solvers = nlohmann::json::array();
  for (const SolverType& s : solverTypes().entries())
    solvers.push_back({{"name", s.name}, {"roles", s.roles}});
  // The constraint families are the keys of the resolved config's
  // constraints section, as every run's metrics file holds it.
  const nlohmann::json config =
      toJson(loadConfig(std::string(MPC_SOURCE_DIR) + "/configs/circle.json"));
  nlohmann::json families = nlohmann::json::array();
  for (const auto& family : config.at("constraints").items()) families.push_back(family.key());
  nlohmann::json kinds = nlohmann::json::object();
  for (const auto& [kind, schema] : kResultSchemas) kinds[kind] = schema;
  return {{"solvers", solvers},
          {"scenarios", scenarios().names()},
          {"tasks", taskTypes().names()},
          {"providers", dynamicsProviders().names()},
          {"cost_terms", costTermsJson()},
          {"constraint_families", families},
          {"models", modelNames()},
          {"result_kinds", kinds}};
}

std::string soakCommand(const std::string& config_path, std::vector<std::string> overrides,
                        const std::string& out, const SoakOptions& options) {
  checkOutputPath(out, "--out");
  // Loaded once for the run's duration and task start, then again with the
  // pushes, so that they are checked as any config's.
  const Config base = loadConfig(config_path, overrides);
  overrides.push_back("disturbance.pushes=" +
                      randomPushes(options.seed, base.task.start_s, base.duration_s).dump());
  const Config c = loadConfig(config_path, overrides);
  nlohmann::json result = runSoak(c, assemble(c), options);
  result["config"] = toJson(c);
  writeFilesAtomically({{out, stampResult(result, "soak").dump(2) + "\n"}});
  return runLabel(c) + ": " + result["status"].get<std::string>() + ", " +
         std::to_string(result["cycles"].get<long>()) + " cycles, " +
         std::to_string(c.disturbance.pushes.size()) + " pushes, " +
         std::to_string(result["samples"].size()) + " samples -> " + out;
}

std::string listText() {
  const nlohmann::json list = listJson();
  std::vector<std::string> solvers;
  for (const auto& s : list["solvers"]) solvers.push_back(s["name"]);
  std::string text = "solvers:" + joined(solvers);
  for (const char* key : {"scenarios", "tasks", "providers"})
    text += std::string("\n") + key + ":" + joined(list[key].get<std::vector<std::string>>());
  text += "\ncost terms (ocp.costs[].type):" + joined(termTypes().names());
  text += "\nmodels:" + joined(list["models"].get<std::vector<std::string>>());
  return text + "\n";
}

}  // namespace mpc
