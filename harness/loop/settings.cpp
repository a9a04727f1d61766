#include "harness/loop/settings.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "problems/costs/terms.h"
#include "problems/keys.h"

namespace mpc {

const char* const kBudgetModes[3] = {"iterations", "wall_clock", "equal_compute"};
const char* const kSchedules[2] = {"authors", "per_node"};

namespace {

using keys::show;

nlohmann::json toJson(const Eigen::Ref<const Eigen::VectorXd>& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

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
      c.ocp.control_bounds.enabled() || !ConstraintSet(c.ocp.constraints, c.arm->nv()).empty();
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

namespace {
nlohmann::json torqueBoundsJson(const ControlBounds& b) {
  if (!b.enabled()) return {{"enabled", false}};
  nlohmann::json limits = nlohmann::json::array();
  for (int i = 0; i < b.lower.size(); ++i) limits.push_back({b.lower[i], b.upper[i]});
  return {{"enabled", true}, {"limits_nm", limits}};
}

nlohmann::json constraintsJson(const Config& c) {
  nlohmann::json j = toJson(c.ocp.constraints);
  j["torque"] = torqueBoundsJson(c.ocp.control_bounds);
  return j;
}

// The resolved config but for ocp.ee_orientation_ref, which toJson adds when set.
// The term list as the config spelled it: the paper's weights, or the list.
nlohmann::json costsJson(const Config& c) {
  if (const auto& w = c.paper_weights)
    return {{"weights",
             {{"ee_tracking", w->ee_tracking},
              {"ee_tracking_terminal", w->ee_tracking_terminal},
              {"ee_reaching", w->ee_reaching},
              {"ee_reaching_terminal", w->ee_reaching_terminal.value()},
              {"state_reg", w->state_reg},
              {"state_reg_terminal", w->state_reg_terminal.value()},
              {"torque_reg", w->torque_reg},
              {"state_w", toJson(w->state_w)},
              {"torque_w", toJson(w->torque_w)},
              {"ee_orientation", w->ee_orientation}}}};
  nlohmann::json list = nlohmann::json::array();
  for (const Cost& term : c.ocp.costs) list.push_back(toJson(term));
  return {{"costs", list}};
}

nlohmann::json keysWithValues(const Config& c) {
  nlohmann::json pushes = nlohmann::json::array();
  for (const Push& p : c.disturbance.pushes)
    pushes.push_back(
        {{"start_s", p.start_s}, {"duration_s", p.duration_s}, {"force_n", toJson(p.force_n)}});
  const BudgetConfig& b = c.solver.budget;
  nlohmann::json j = {{"label", c.label},
          {"scenario", c.scenario},
          {"duration_s", c.duration_s},
          {"model", c.model},
          {"ee_site", c.ee_site},
          {"provider", c.provider},
          {"ocp", {{"horizon", c.ocp.horizon}, {"dt_s", c.ocp.dt_s}}},
          {"constraints", constraintsJson(c)},
          {"initial_q", toJson(c.initial_q)},
          {"task",
           {{"type", c.task.type},
            {"start_s", c.task.start_s},
            {"score_from_s", c.task.score_from_s},
            {"score_to_s", c.task.score_to_s},
            {"schedule", toString(c.task.schedule)}}},
          {"disturbance", {{"body", c.disturbance.body}, {"pushes", pushes}}},
          {"solver",
           {{"name", c.solver.name},
            {"params", c.solver.params},
            {"budget",
             {{"mode", toString(b.mode)},
              {"iterations", b.iterations},
              {"wall_us", b.wall_us},
              {"tolerance", b.tolerance}}},
            {"feedback", c.solver.feedback},
            {"warmup_iterations", c.solver.warmup_iterations},
            {"warmup_tolerance", c.solver.warmup_tolerance}}},
          {"plant",
           {{"model", c.plant.model},
            {"payload_kg", c.plant.payload_kg},
            {"payload_offset_m", toJson(c.plant.payload_offset_m)},
            {"frictionloss", toJson(c.plant.frictionloss)},
            {"damping", toJson(c.plant.damping)},
            {"armature", toJson(c.plant.armature)},
            {"ocp_mass_scale", c.plant.ocp_mass_scale},
            {"measurement_delay_cycles", c.plant.measurement_delay_cycles},
            {"q_noise_std", c.plant.q_noise_std},
            {"v_noise_std", c.plant.v_noise_std},
            {"torque_delay_cycles", c.plant.torque_delay_cycles},
            {"torque_noise_std", c.plant.torque_noise_std},
            {"seed", c.plant.seed},
            {"timestep_s", c.plant.timestep_s}}}};
  j["task"].update(c.task.motion->keys());
  j["ocp"].update(costsJson(c));
  return j;
}
}  // namespace

nlohmann::json toJson(const Config& c) {
  nlohmann::json json = keysWithValues(c);
  // Only when set: unset it is the site's orientation at x_ref, and a config
  // may not spell a default as null.
  if (c.paper_weights)
    if (const auto& q = c.paper_weights->ee_orientation_ref)
      json["ocp"]["ee_orientation_ref"] = {q->w(), q->x(), q->y(), q->z()};
  return json;
}

}  // namespace mpc
