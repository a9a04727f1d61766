#include "harness/closed_loop.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>

#include "harness/build_info.h"
#include "harness/calibration.h"
#include "harness/plant.h"
#include "harness/scenario.h"
#include "solvers/budget.h"
#include "solvers/registry.h"

namespace mpc {

namespace {

// MuJoCo resets the data when qpos, qvel or qacc go bad, so a diverged plant
// shows in the warning counters rather than in a non-finite state.
bool plantDiverged(const mjData* d, int nv) {
  for (int w : {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC})
    if (d->warning[w].number > 0) return true;
  return !(Eigen::Map<const Vec>(d->qpos, nv).allFinite() &&
           Eigen::Map<const Vec>(d->qvel, nv).allFinite());
}

// One line on stderr: rewritten in place on a terminal, else a plain line
// every few simulated seconds (logs of batch runs stay short).
class Progress {
 public:
  Progress(bool enabled, std::string label, double duration_s)
      : enabled_(enabled),
        tty_(isatty(STDERR_FILENO)),
        label_(std::move(label)),
        duration_s_(duration_s) {}
  // Ends the line on a terminal also when the run ends by an exception, so
  // that an error message starts a line of its own.
  ~Progress() {
    if (enabled_ && tty_ && next_s_ > 0) std::fprintf(stderr, "\n");
  }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void update(double t_s) {
    if (!enabled_ || t_s < next_s_) return;
    next_s_ = t_s + (tty_ ? 0.1 : 2.0);
    std::fprintf(stderr, tty_ ? "\r%s: t = %.1f of %.1f s" : "%s: t = %.1f of %.1f s\n",
                 label_.c_str(), t_s, duration_s_);
    std::fflush(stderr);
  }

 private:
  bool enabled_, tty_;
  std::string label_;
  double duration_s_, next_s_ = 0;
};

nlohmann::json solveJson(const SolveResult& r, double elapsed_us) {
  return {{"iterations", r.iterations},
          {"status", toString(r.status)},
          {"initial_cost", finiteOrNull(r.initial_cost)},
          {"cost", finiteOrNull(r.cost)},
          {"grad_norm", finiteOrNull(r.grad_norm)},
          {"elapsed_us", elapsed_us}};
}

// One closed loop from the warm-up to the last cycle or the divergence.
struct Simulation {
  std::vector<CycleRecord> records;
  std::vector<double> torques_nm;  // nv per record
  std::vector<double> positions_rad;  // the plant's q, nv per record
  // Per record, each constraint family's violation at the plant's state.
  std::vector<double> violations;
  bool diverged = false;
  long diverged_at = -1;
  std::string cause;
  int cycle_iterations = 0;  // the per-cycle budget (the calibrated count in equal_compute)
  nlohmann::json budget, warmup, status_counts = nlohmann::json::object();
  bool feedback_used = false;
  std::vector<SampledProblem> problems;  // of the cycles asked for that the run reached
  long cycles = 0;  // completed, whether their records were kept or not
};

// What a simulation is asked for beyond its config.
struct SimulationRequest {
  bool progress = false;  // report progress on stderr, with the label
  std::string label;
  // equal_compute: the count to run instead of calibrating one (0: calibrate).
  // The reference run without pushes reuses its run's count.
  int calibrated_iterations = 0;
  std::vector<size_t> sample_cycles;  // ascending: the cycles whose problems to keep
  bool keep_records = true;  // false: no time series (a soak's 600 000 cycles)
  std::function<void(const CycleRecord&)> on_cycle;  // each cycle's record, when set
};

// Problems sampled per run: for the equal_compute calibration (from its
// pilot) and for per_iteration_fit (from the run itself).
const size_t kSampledProblems = 100;
// The pilot: the config at the large timed count, from t = 0 until shortly
// after the task's start (or the run's end), sampled over its last 2 s: the
// hold before the start, the transient onto the circle and tracking. At that
// count the warm starts are about as converged as in an equal_compute loop,
// which DDP's cost per iteration depends on (its line search), and a timed
// solve of the large count repeats the pilot's own (from a reset solver).
const int kPilotIterations = kLargeIterations;
const double kPilotAfterStart_s = 1.5;
const double kPilotSampleSpan_s = 2.0;

Simulation simulate(const Config& c, const SimulationRequest& request);

// budget.calibration of an equal_compute run, its count in `iterations`.
// Throws CalibrationDiverged when the pilot diverged before its first sample
// or the solver diverged on every problem timed.
nlohmann::json calibrateOnPilot(const Config& c, const SimulationRequest& request,
                                int& iterations) {
  Config pilot = c;
  pilot.duration_s = std::min(c.duration_s, c.task.start_s + kPilotAfterStart_s);
  pilot.solver.budget.mode = BudgetMode::Iterations;
  pilot.solver.budget.iterations = kPilotIterations;
  const double dt = c.arm->mj()->opt.timestep;
  SimulationRequest r;
  r.progress = request.progress;
  r.label = request.label + " (calibration pilot)";
  r.sample_cycles =
      evenlySpaced(cycleAt(std::max(0.0, pilot.duration_s - kPilotSampleSpan_s), dt),
                   cycleCount(pilot.duration_s, dt), kSampledProblems);
  const Simulation run = simulate(pilot, r);
  if (run.problems.empty())
    throw CalibrationDiverged("equal_compute calibration: its pilot loop (" +
                              std::to_string(kPilotIterations) +
                              " iterations per cycle) diverged before its first sample: " +
                              run.cause);
  const Calibration calibration = calibrateIterations(c, c.solver, run.problems);
  iterations = calibration.iterations;
  nlohmann::json j = toJson(calibration);
  j["pilot"] = {{"iterations", kPilotIterations},
                {"duration_s", pilot.duration_s},
                {"cycles", run.records.size()},
                {"status", run.diverged ? "diverged" : "ok"}};
  return j;
}

Simulation simulateUnchecked(const Config& c, const SimulationRequest& request) {
  const ArmModel& arm = *c.arm;  // the OCP's
  const ArmModel& plant_arm = *c.plant_arm;
  const mjModel* m = plant_arm.mj();
  const int nv = arm.nv();
  const double plant_dt = m->opt.timestep;
  const long cycles = cycleCount(c.duration_s, plant_dt);
  const int site = plant_arm.eeSite();
  const int body = mj_name2id(m, mjOBJ_BODY, c.disturbance.body.c_str());

  Ocp ocp(c.dynamics, c.ocp);
  auto solver = makeSolver(c.solver.name, c.solver.params);
  MjDataPtr plant = plant_arm.makeData();
  mjData* d = plant.get();
  mju_copy(d->qpos, c.initial_q.data(), nv);
  mj_forward(m, d);

  Vec x = Vec::Zero(2 * nv);
  x.head(nv) = c.initial_q;
  ocp.setInitialState(x);
  setNodeTargets(ocp, c.task, 0.0);
  Trajectory traj = Trajectory::constant(ocp, ocp.gravity(c.initial_q));

  Simulation sim;
  auto diverge = [&](long cycle, const std::string& why) {
    sim.diverged = true;
    sim.diverged_at = cycle;
    sim.cause = why;
  };

  if (c.solver.warmup_iterations > 0) {
    Stopwatch clock;
    const SolveResult& warm =
        solver->solve(ocp, traj, Budget{c.solver.warmup_iterations, 0, c.solver.warmup_tolerance});
    sim.warmup = solveJson(warm, clock.us());
    if (warm.status == SolveStatus::Diverged) diverge(0, "the warm-up solve diverged");
  } else {
    sim.warmup = {{"iterations", 0}, {"status", "skipped"}};
  }

  const BudgetConfig& b = c.solver.budget;
  Budget budget{b.iterations, 0, b.tolerance};
  double deadline_us = plant_dt * 1e6;
  sim.budget = {{"mode", toString(b.mode)}, {"tolerance", b.tolerance}};
  if (b.mode == BudgetMode::WallClock) budget.wall_us = deadline_us = b.wall_us;
  if (b.mode == BudgetMode::EqualCompute) {
    deadline_us = b.wall_us;
    if (request.calibrated_iterations > 0) {
      budget.iterations = request.calibrated_iterations;
    } else if (!sim.diverged) {
      try {
        sim.budget["calibration"] = calibrateOnPilot(c, request, budget.iterations);
      } catch (const CalibrationDiverged& e) {
        diverge(0, e.what());
        budget.iterations = 0;  // no count was fitted
      }
    }
  }
  if (b.mode != BudgetMode::Iterations) sim.budget["wall_us"] = b.wall_us;
  sim.budget["iterations"] = sim.cycle_iterations = budget.iterations;
  sim.budget["deadline_us"] = deadline_us;

  // The latest solution delivered to the plant: the current one when its
  // solve met the deadline, else the one before (see configs/README.md).
  Vec delivered_u0 = traj.us[0], delivered_x0 = traj.xs[0];
  Mat delivered_K = Mat::Zero(nv, 2 * nv);
  bool delivered_has_gains = false;
  auto deliver = [&] {
    delivered_u0 = traj.us[0];
    delivered_x0 = traj.xs[0];
    const std::vector<Mat>& gains = solver->feedbackGains();
    delivered_has_gains = c.solver.feedback && !gains.empty();
    if (delivered_has_gains) delivered_K = gains[0];
    sim.feedback_used = sim.feedback_used || delivered_has_gains;
  };
  deliver();

  Vec u(nv), dx(2 * nv);
  const Vec& lower = arm.torqueLower();
  const Vec& upper = arm.torqueUpper();
  // What the solver sees of the plant and what the plant gets of its torques
  // (exact and at once by default). Until the first command arrives the
  // plant holds the one computed before the loop, from x0.
  Sensor sensor(c.plant, x);
  Actuator actuator(c.plant, delivered_u0.cwiseMax(lower).cwiseMin(upper), lower, upper);
  // Both timed modes deliver a late solve's solution a cycle late, as a
  // real-time driver would (configs/README.md, deadlines).
  const bool timed = b.mode != BudgetMode::Iterations;
  std::array<long, 5> status_counts{};
  if (request.keep_records) {
    sim.records.reserve(cycles);
    sim.torques_nm.reserve(cycles * nv);
    sim.positions_rad.reserve(cycles * nv);
  }
  CycleRecord unkept;  // the record of a cycle when none are kept
  // Sized before the loop, so that a sampled cycle copies into storage it has.
  sim.problems.assign(request.sample_cycles.size(), {0, x, traj});
  // The constraints at the plant's state: its q, v and site position.
  const ConstraintSet& constraints = ocp.constraints();
  const auto plant_state = c.dynamics->createData();
  Vec g(constraints.dim());
  if (request.keep_records) sim.violations.reserve(cycles * constraints.families().size());
  size_t next_sample = 0;
  Progress progress(request.progress, request.label, c.duration_s);

  for (long i = 0; i < cycles && !sim.diverged; ++i) {
    const double t = i * plant_dt;
    // Step 1 computes the kinematics at the current state (the site position
    // the error is measured at); step 2 integrates with the new ctrl.
    mj_step1(m, d);
    x.head(nv) = Eigen::Map<const Vec>(d->qpos, nv);
    x.tail(nv) = Eigen::Map<const Vec>(d->qvel, nv);
    const Vec& measured = sensor.measure(x);
    ocp.setInitialState(measured);
    setNodeTargets(ocp, c.task, t);
    if (next_sample < request.sample_cycles.size() &&
        request.sample_cycles[next_sample] == static_cast<size_t>(i)) {
      SampledProblem& p = sim.problems[next_sample++];
      p.t_s = t;
      p.x0 = measured;
      p.warm = traj;
    }

    Stopwatch clock;
    const SolveResult& result = solver->solve(ocp, traj, budget);
    const double solve_us = clock.us();
    ++status_counts[static_cast<int>(result.status)];
    if (result.status == SolveStatus::Diverged) {
      diverge(i, "the solver returned status diverged");
      break;
    }
    const bool late = timed && solve_us > deadline_us;
    if (!late) deliver();
    u = delivered_u0;
    if (delivered_has_gains) {
      dx = measured - delivered_x0;
      u.noalias() += delivered_K * dx;
    }
    if (late) deliver();
    if (!u.allFinite()) {
      diverge(i, "the torque is not finite");
      break;
    }
    const double torque_violation = boundViolation(ocp.controlBounds(), u);
    bool saturated = false;
    for (int j = 0; j < nv; ++j) {
      const double clamped = std::clamp(u[j], lower[j], upper[j]);
      saturated = saturated || clamped != u[j];
      u[j] = clamped;
    }
    const Vec& applied = actuator.apply(u);

    CycleRecord& r = request.keep_records ? sim.records.emplace_back() : unkept;
    r.t_s = t;
    r.target_m = targetAt(c.task, t);
    r.ee_m = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site);
    r.tracking_error_mm = 1000 * (r.ee_m - r.target_m).norm();
    r.cost = ocp.runningTerms(x, applied);
    r.solve_time_us = solve_us;
    r.iterations = result.iterations;
    r.force_n = pushForceAt(c.disturbance, t);
    r.deadline_miss = solve_us > deadline_us;
    r.saturated = saturated;
    r.torque_violation_nm = torque_violation;
    if (request.keep_records) {
      sim.torques_nm.insert(sim.torques_nm.end(), applied.data(), applied.data() + nv);
      sim.positions_rad.insert(sim.positions_rad.end(), x.data(), x.data() + nv);
      if (!constraints.empty()) {
        plant_state->ee_pos = r.ee_m;
        constraints.calc(*plant_state, x, g);
        for (const ConstraintSet::Family& f : constraints.families())
          sim.violations.push_back(violation(g, f.row, f.residual->dim()));
      }
    }

    mju_copy(d->ctrl, applied.data(), nv);
    mju_copy3(d->xfrc_applied + 6 * body, r.force_n.data());
    mj_step2(m, d);
    if (plantDiverged(d, nv)) diverge(i, "the plant's state went bad (MuJoCo reset it)");
    ++sim.cycles;
    if (request.on_cycle) request.on_cycle(r);
    progress.update(t + plant_dt);
  }
  sim.problems.resize(next_sample);
  for (int s = 0; s < static_cast<int>(status_counts.size()); ++s)
    if (status_counts[s] > 0)
      sim.status_counts[toString(static_cast<SolveStatus>(s))] = status_counts[s];
  return sim;
}

// A MuJoCo error (say its stack overflows in a pile of contacts) is the
// model's, not the solver's: a failed run naming the model file.
Simulation simulate(const Config& c, const SimulationRequest& request) {
  try {
    return simulateUnchecked(c, request);
  } catch (const MujocoError& e) {
    throw std::runtime_error("model file " + c.model + ": MuJoCo error during the run: " +
                             e.what());
  }
}

}  // namespace

RunResult runClosedLoop(const Config& c, const RunOptions& options) {
  Stopwatch wall;
  const std::string label = c.scenario + "/" + c.solver.name;
  const double plant_dt = c.arm->mj()->opt.timestep;
  SimulationRequest request;
  request.progress = options.progress;
  request.label = label;
  request.sample_cycles = evenlySpaced(0, cycleCount(c.duration_s, plant_dt), kSampledProblems);
  request.on_cycle = options.on_cycle;
  Simulation sim = simulate(c, request);
  // After the run, so that its timing does not share the machine with the loop's.
  nlohmann::json per_iteration_fit = perIterationFit(c, sim.problems);
  per_iteration_fit["from"] = "post_run";

  // Push responses are measured against the same run without the pushes.
  std::vector<CycleRecord> reference;
  nlohmann::json reference_json;
  if (!c.disturbance.pushes.empty() && !sim.records.empty()) {
    Config nominal = c;
    nominal.disturbance.pushes.clear();
    SimulationRequest nominal_request;
    nominal_request.progress = options.progress;
    nominal_request.label = label + " (reference without pushes)";
    nominal_request.calibrated_iterations = sim.cycle_iterations;
    Stopwatch clock;
    Simulation ref = simulate(nominal, nominal_request);
    reference_json = {{"status", ref.diverged ? "diverged" : "ok"},
                      {"cycles", ref.records.size()},
                      {"wall_time_s", clock.us() * 1e-6}};
    reference = std::move(ref.records);
  }

  RunResult run;
  run.metrics = cycleMetrics(c, sim.records, reference, plant_dt);
  run.metrics.update({{"status", sim.diverged ? "diverged" : "ok"},
                      {"solver", c.solver.name},
                      {"scenario", c.scenario},
                      {"cycles", sim.records.size()},
                      {"plant_timestep_s", plant_dt},
                      {"config", toJson(c)},
                      {"budget", sim.budget},
                      {"warmup", sim.warmup},
                      {"solve_status_counts", sim.status_counts},
                      {"feedback_used", sim.feedback_used},
                      {"per_iteration_fit", per_iteration_fit},
                      {"build", buildInfo()}});
  if (!reference_json.is_null()) run.metrics["reference_run"] = reference_json;
  const ConstraintSet constraints(c.ocp.constraints, c.arm->nv());
  if (!constraints.empty())
    run.metrics["constraints"].update(constraintMetrics(c, constraints, sim.violations, plant_dt));
  if (sim.diverged) {
    run.metrics["diverged_at_cycle"] = sim.diverged_at;
    run.metrics["divergence"] = sim.cause;
  }
  run.metrics["wall_time_s"] = wall.us() * 1e-6;
  run.cycles = std::move(sim.records);
  run.torques_nm = std::move(sim.torques_nm);
  run.positions_rad = std::move(sim.positions_rad);
  return run;
}

LoopOutcome runLoop(const Config& c, const RunOptions& options) {
  SimulationRequest request;
  request.progress = options.progress;
  request.label = c.scenario + "/" + c.solver.name;
  request.keep_records = false;
  request.on_cycle = options.on_cycle;
  Simulation sim = simulate(c, request);
  LoopOutcome out;
  out.cycles = sim.cycles;
  out.diverged = sim.diverged;
  out.diverged_at = sim.diverged_at;
  out.cause = sim.cause;
  out.budget = sim.budget;
  out.warmup = sim.warmup;
  out.status_counts = sim.status_counts;
  return out;
}

}  // namespace mpc
