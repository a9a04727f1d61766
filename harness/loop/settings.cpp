#include "harness/loop/settings.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "problems/keys.h"

namespace mpc {

const char* const kBudgetModes[3] = {"iterations", "wall_clock", "equal_compute"};
const char* const kSchedules[2] = {"authors", "per_node"};

namespace {
using keys::show;
}  // namespace

const Registry<ScenarioType>& scenarios() {
  static const Registry<ScenarioType> table(
      "scenario", {
                      {"circle", "the paper's circle: a config with pushes is rejected"},
                      {"disturbance", "the circle with defaultPushes() unless disturbance.pushes"},
                      {"circle-wall", "nothing: its config holds the wall"},
                      {"circle-joint-limit", "nothing: its config holds the joint limit"},
                  });
  return table;
}

nlohmann::json runIdentity(const Config& c) {
  const BudgetConfig& b = c.solver.budget;
  std::string budget = std::to_string(b.iterations) + " it";
  if (b.mode == BudgetMode::WallClock) budget = show(b.wall_us) + " us";
  if (b.mode == BudgetMode::EqualCompute) budget = show(b.wall_us) + " us equal compute";
  const bool constrained =
      c.ocp.control_bounds.enabled() ||
      std::any_of(c.ocp.constraints.begin(), c.ocp.constraints.end(),
                  [](const ConstraintFamily& f) { return f.residual->size() > 0; });
  return {{"model", std::filesystem::path(c.model).stem().string()},
          {"task", c.task.type},
          {"solver", c.solver.name},
          {"budget", budget},
          {"pushes", c.disturbance.pushes.size()},
          {"constrained", constrained},
          {"label", c.label}};
}

std::string runLabel(const Config& c) {
  const nlohmann::json id = runIdentity(c);
  std::string line;
  for (const char* key : {"model", "task", "solver", "budget"})
    line += (line.empty() ? "" : " ") + id[key].get<std::string>();
  if (const size_t pushes = id["pushes"]; pushes > 0)
    line += ", " + std::to_string(pushes) + (pushes == 1 ? " push" : " pushes");
  if (id["constrained"].get<bool>()) line += ", constrained";
  if (!c.label.empty()) line += " [" + c.label + "]";
  return line;
}

const char* toString(BudgetMode mode) { return kBudgetModes[static_cast<int>(mode)]; }
const char* toString(Schedule schedule) { return kSchedules[static_cast<int>(schedule)]; }

long cycleCount(double duration_s, double timestep_s) {
  return std::lround(duration_s / timestep_s);
}

size_t cycleAt(double t_s, double timestep_s) {
  return static_cast<size_t>(std::max(0.0, std::ceil(t_s / timestep_s - 1e-9)));
}

}  // namespace mpc
