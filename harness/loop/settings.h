// A benchmark run as data, what the closed loop takes: the scenario, the OCP,
// the task, the pushes and the solver with its budget (configs/README.md
// documents every key and its default), and their echo in the result files.
// Reading a config document into these settings is the application's
// (harness/app/config.h); the models and the provider a run is built from
// are assemble(config)'s (harness/loop/assembly.h).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "harness/loop/tasks/registry.h"
#include "problems/ocp.h"
#include "problems/registry.h"

namespace mpc {

// Bad input from the user (config, --set, command line): the CLI exits 2.
// The message names the file and the key path.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The config's `scenario`: what it selects beyond the config's own keys. It
// names the study section a run belongs to (REPORT.md groups by it), not the
// run: a run's label is runLabel(). The constrained circles are the circle
// with constraints (their configs).
struct ScenarioType {
  const char* name;
  const char* selects;  // one line: what the name changes
};
const Registry<ScenarioType>& scenarios();

// How the nodes get their targets and tracking weights (harness/loop/scenario.h):
// by the cycle's phase with the terminal node at running node N-1's target
// (the authors'), or each node by the phase of its own time with the terminal
// node at t + N dt (this suite before it followed the authors).
enum class Schedule { Authors, PerNode };
const char* toString(Schedule schedule);
extern const char* const kSchedules[2];  // the config's spellings, in the enum's order

// The task (`task.type`, harness/loop/tasks/) and when it starts: before start_s
// the nodes reach for its start point motion->position(0), from then on they
// follow it (harness/loop/scenario.h). The paper's task is the circle
// p(t) = center + (0, r sin(w s), r (1 - cos(w s))), s = t - start_s.
// The scored window's defaults are derived: from start_s (or 0 when the run
// ends before it) to duration_s.
struct TaskConfig {
  std::string type = kDefaultTaskType;
  std::shared_ptr<const Task> motion;  // the type's geometry and time law
  double start_s = 2.0;
  double score_from_s = 2.0;
  double score_to_s = 17.0;
  Schedule schedule = Schedule::Authors;
};

struct Push {
  double start_s = 0;
  double duration_s = 1.0;
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
};

struct DisturbanceConfig {
  std::string body;  // the model's defaults', else the body of the tracked site
  std::vector<Push> pushes;
};

enum class BudgetMode { Iterations, WallClock, EqualCompute };
const char* toString(BudgetMode mode);
extern const char* const kBudgetModes[3];  // the config's spellings, in the enum's order

struct BudgetConfig {
  BudgetMode mode = BudgetMode::Iterations;
  int iterations = 8;     // the count (iterations), or a cap (wall_clock)
  double wall_us = 1000;  // the deadline (wall_clock), or the time to match (equal_compute)
  double tolerance = 0;   // 0: never stop early
};

struct SolverConfig {
  std::string name = "agd";
  nlohmann::json params = nlohmann::json::object();  // resolved: the solver's full parameter set
  BudgetConfig budget;
  bool feedback = false;
  int warmup_iterations = 10000;
  double warmup_tolerance = 1e-8;
};

// The simulated robot where it differs from the OCP's view of it
// (configs/README.md, "plant"). Every default leaves the plant the OCP's own
// model with the exact state, measured and actuated at once.
struct PlantConfig {
  std::string model;  // resolved path; the config's `model` by default
  double payload_kg = 0;
  Eigen::Vector3d payload_offset_m = Eigen::Vector3d::Zero();  // in the end-effector body's frame
  // Per dof, added to the plant model's own values (nv entries).
  Vec frictionloss, damping, armature;
  double ocp_mass_scale = 1;  // the OCP's link masses and inertias, times this
  int measurement_delay_cycles = 0;
  double q_noise_std = 0, v_noise_std = 0;
  int torque_delay_cycles = 0;
  double torque_noise_std = 0;
  int seed = 0;
  double timestep_s = 0;  // the control cycle; resolved: the model's own timestep by default
};

struct Config {
  std::string label;  // names a variant of the study (REPORT.md groups runs by it); "" the main one
  std::string scenario = "circle";
  double duration_s = 17.0;
  std::string model;  // resolved path
  std::string ee_site = "ee";  // the tracked site of the model
  std::string provider = "analytic";
  OcpSettings ocp;  // the term list and x_ref resolved
  // The paper's weights when the config gave its terms so (ocp.weights; the
  // metrics echo that spelling), every weight resolved; unset for ocp.costs.
  std::optional<CostWeights> paper_weights;
  Vec initial_q;
  TaskConfig task;
  DisturbanceConfig disturbance;
  SolverConfig solver;
  PlantConfig plant;
};

// The run's time grid: cycle i runs at t = i timestep, and a run has
// cycleCount(duration_s, timestep) cycles.
long cycleCount(double duration_s, double timestep_s);
// The first cycle at or after t (a tolerance so that 2.0 s is cycle 2000
// despite rounding in 0.001).
size_t cycleAt(double t_s, double timestep_s);

// What a run runs, its identity in the metrics ("run"): the model file's stem,
// the task type, the solver, the budget ("8 it", "1000 us", "1000 us equal
// compute"), the pushes, whether any constraint family is on, and the label.
nlohmann::json runIdentity(const Config& config);
// The identity in one line, as progress lines and summaries print a run:
// "panda figure_eight agd 8 it", then ", 4 pushes", ", constrained" and
// " [label]" when they apply.
std::string runLabel(const Config& config);

}  // namespace mpc
