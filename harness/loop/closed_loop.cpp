#include "harness/loop/closed_loop.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>

#include "harness/loop/build_info.h"
#include "harness/loop/calibration.h"
#include "harness/loop/controller.h"
#include "harness/loop/plant.h"
#include "harness/loop/scenario.h"
#include "solvers/budget.h"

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

Simulation simulate(const Config& c, const Assembly& a, const SimulationRequest& request);

// budget.calibration of an equal_compute run; sets the controller's count.
// Throws CalibrationDiverged when the pilot diverged before its first sample
// or the solver diverged on every problem timed.
nlohmann::json calibrateOnPilot(const Config& c, const Assembly& a,
                                const SimulationRequest& request, Controller& controller) {
  Config pilot = c;
  pilot.duration_s = std::min(c.duration_s, c.task.start_s + kPilotAfterStart_s);
  pilot.solver.budget.mode = BudgetMode::Iterations;
  pilot.solver.budget.iterations = kPilotIterations;
  const double dt = c.plant.timestep_s;
  SimulationRequest r;
  r.progress = request.progress;
  r.label = request.label + " (calibration pilot)";
  r.sample_cycles =
      evenlySpaced(cycleAt(std::max(0.0, pilot.duration_s - kPilotSampleSpan_s), dt),
                   cycleCount(pilot.duration_s, dt), kSampledProblems);
  const Simulation run = simulate(pilot, a, r);
  if (run.problems.empty())
    throw CalibrationDiverged("equal_compute calibration: its pilot loop (" +
                              std::to_string(kPilotIterations) +
                              " iterations per cycle) diverged before its first sample: " +
                              run.cause);
  const Calibration calibration = calibrateIterations(c, a, c.solver, run.problems);
  controller.setIterations(calibration.iterations);
  nlohmann::json j = toJson(calibration);
  j["pilot"] = {{"iterations", kPilotIterations},
                {"duration_s", pilot.duration_s},
                {"cycles", run.records.size()},
                {"status", run.diverged ? "diverged" : "ok"}};
  return j;
}

// The steps of a simulation, in the order of a cycle: the warm-up and the
// budget before the loop; per cycle sensing, the controller's update,
// actuation, recording and the plant's step.
class Loop {
 public:
  Loop(const Config& c, const Assembly& a, const SimulationRequest& request)
      : c_(c),
        a_(a),
        request_(request),
        m_(a.plant_arm->mj()),
        nv_(a.arm->nv()),
        site_(a.plant_arm->eeSite()),
        body_(mj_name2id(m_, mjOBJ_BODY, c.disturbance.body.c_str())),
        controller_(c, a),
        plant_(a.plant_arm->makeData()),
        x_(Vec::Zero(2 * nv_)),
        u_(nv_),
        lower_(a.arm->torqueLower()),
        upper_(a.arm->torqueUpper()),
        plant_state_(controller_.ocp().createDynamicsData()),
        plant_constraints_(controller_.ocp().constraints().createData(
            controller_.ocp().familyFrames())),
        progress_(request.progress, request.label, c.duration_s) {
    // The plant's ids of the frames' sites (config.cpp checks it has them).
    const mjModel* ocp_model = a.arm->mj();
    for (int f = 0; f < plant_state_->frameCount(); ++f)
      plant_sites_.push_back(mj_name2id(
          m_, mjOBJ_SITE, mj_id2name(ocp_model, mjOBJ_SITE, plant_state_->frame(f).site)));
    mju_copy(plant_->qpos, c.initial_q.data(), nv_);
    mj_forward(m_, plant_.get());
    x_.head(nv_) = c.initial_q;
  }

  Simulation run() {
    warmUp();
    setBudget();
    // What the solver sees of the plant and what the plant gets of its
    // torques (exact and at once by default). Until the first command
    // arrives the plant holds the one computed before the loop, from x0.
    Sensor sensor(c_.plant, x_);
    Actuator actuator(c_.plant, controller_.delivered().cwiseMax(lower_).cwiseMin(upper_), lower_,
                      upper_);
    const double dt = m_->opt.timestep;
    const long cycles = cycleCount(c_.duration_s, dt);
    reserve(cycles);
    for (long i = 0; i < cycles && !sim_.diverged; ++i) {
      const double t = i * dt;
      const Vec& measured = sense(sensor);
      sample(i, t, measured);
      const Vec& command = controller_.update(t, measured);
      const SolveResult& result = controller_.lastSolve();
      ++status_counts_[static_cast<int>(result.status)];
      if (result.status == SolveStatus::Diverged) {
        diverge(i, "the solver returned status diverged");
        break;
      }
      if (!command.allFinite()) {
        diverge(i, "the torque is not finite");
        break;
      }
      CycleRecord& r = request_.keep_records ? sim_.records.emplace_back() : unkept_;
      const Vec& applied = actuate(command, actuator, r);
      record(t, applied, r);
      step(i, applied, r.force_n);
      ++sim_.cycles;
      if (request_.on_cycle) request_.on_cycle(r);
      progress_.update(t + dt);
    }
    sim_.problems.resize(next_sample_);
    for (int s = 0; s < static_cast<int>(status_counts_.size()); ++s)
      if (status_counts_[s] > 0)
        sim_.status_counts[toString(static_cast<SolveStatus>(s))] = status_counts_[s];
    sim_.feedback_used = controller_.feedbackUsed();
    return std::move(sim_);
  }

 private:
  void diverge(long cycle, const std::string& why) {
    sim_.diverged = true;
    sim_.diverged_at = cycle;
    sim_.cause = why;
  }

  // The controller from the arm at rest where it starts, converged on the
  // first cycle's problem (unless solver.warmup_iterations is 0).
  void warmUp() {
    const SolveResult* warm = controller_.reset(x_);
    if (!warm) {
      sim_.warmup = {{"iterations", 0}, {"status", "skipped"}};
      return;
    }
    sim_.warmup = solveJson(*warm, controller_.solveUs());
    if (warm->status == SolveStatus::Diverged) diverge(0, "the warm-up solve diverged");
  }

  // The per-cycle budget as the metrics file reports it; equal_compute's
  // count calibrated on a pilot here, or the one the request carries.
  void setBudget() {
    const BudgetConfig& b = c_.solver.budget;
    sim_.budget = {{"mode", toString(b.mode)}, {"tolerance", b.tolerance}};
    if (b.mode == BudgetMode::EqualCompute) {
      if (request_.calibrated_iterations > 0) {
        controller_.setIterations(request_.calibrated_iterations);
      } else if (!sim_.diverged) {
        try {
          sim_.budget["calibration"] = calibrateOnPilot(c_, a_, request_, controller_);
        } catch (const CalibrationDiverged& e) {
          diverge(0, e.what());  // no count was fitted: the budget's stays 0
        }
      }
    }
    if (b.mode != BudgetMode::Iterations) sim_.budget["wall_us"] = b.wall_us;
    sim_.budget["iterations"] = sim_.cycle_iterations = controller_.budget().iterations;
    sim_.budget["deadline_us"] = controller_.deadlineUs();
  }

  void reserve(long cycles) {
    if (request_.keep_records) {
      sim_.records.reserve(cycles);
      sim_.torques_nm.reserve(cycles * nv_);
      sim_.positions_rad.reserve(cycles * nv_);
      sim_.violations.reserve(cycles * controller_.ocp().constraints().families().size());
    }
    // Sized before the loop, so that a sampled cycle copies into storage it has.
    sim_.problems.assign(request_.sample_cycles.size(), {0, x_, controller_.trajectory()});
    g_.resize(controller_.ocp().constraints().dim());
  }

  // Step 1 computes the kinematics at the current state (the site position
  // the error is measured at); the sensor gives the state the controller reads.
  const Vec& sense(Sensor& sensor) {
    mj_step1(m_, plant_.get());
    x_.head(nv_) = Eigen::Map<const Vec>(plant_->qpos, nv_);
    x_.tail(nv_) = Eigen::Map<const Vec>(plant_->qvel, nv_);
    return sensor.measure(x_);
  }

  // The cycle's problem when it is one of those asked for: the measured state
  // and the warm start its solve starts from.
  void sample(long i, double t, const Vec& measured) {
    if (next_sample_ >= request_.sample_cycles.size() ||
        request_.sample_cycles[next_sample_] != static_cast<size_t>(i))
      return;
    SampledProblem& p = sim_.problems[next_sample_++];
    p.t_s = t;
    p.x0 = measured;
    p.warm = controller_.trajectory();
  }

  // The command clamped to the motors' limits (the record's torque violation
  // is of the command itself, against the OCP's bounds), then the actuator's.
  const Vec& actuate(const Vec& command, Actuator& actuator, CycleRecord& r) {
    u_ = command;
    r.torque_violation_nm = boundViolation(controller_.ocp().controlBounds(), u_);
    r.saturated = false;
    for (int j = 0; j < nv_; ++j) {
      const double clamped = std::clamp(u_[j], lower_[j], upper_[j]);
      r.saturated = r.saturated || clamped != u_[j];
      u_[j] = clamped;
    }
    return actuator.apply(u_);
  }

  void record(double t, const Vec& applied, CycleRecord& r) {
    r.t_s = t;
    r.target_m = targetAt(c_.task, t);
    r.ee_m = Eigen::Map<const Eigen::Vector3d>(plant_->site_xpos + 3 * site_);
    r.tracking_error_mm = 1000 * (r.ee_m - r.target_m).norm();
    r.cost = controller_.runningCost(x_, applied);
    r.solve_time_us = controller_.solveUs();
    r.iterations = controller_.lastSolve().iterations;
    r.force_n = pushForceAt(c_.disturbance, t);
    r.deadline_miss = controller_.missedDeadline();
    if (!request_.keep_records) return;
    sim_.torques_nm.insert(sim_.torques_nm.end(), applied.data(), applied.data() + nv_);
    sim_.positions_rad.insert(sim_.positions_rad.end(), x_.data(), x_.data() + nv_);
    // The constraints at the plant's state: its q, v and site positions.
    const ConstraintSet& constraints = controller_.ocp().constraints();
    if (constraints.empty()) return;
    for (int f = 0; f < plant_state_->frameCount(); ++f)
      plant_state_->frame(f).pos =
          Eigen::Map<const Eigen::Vector3d>(plant_->site_xpos + 3 * plant_sites_[f]);
    constraints.calc(*plant_constraints_, *plant_state_, x_, g_);
    for (const ConstraintSet::Family& f : constraints.families())
      sim_.violations.push_back(violation(g_, f.row, f.residual->size()));
  }

  // Step 2 integrates with the applied torque and the push.
  void step(long i, const Vec& applied, const Eigen::Vector3d& force_n) {
    mju_copy(plant_->ctrl, applied.data(), nv_);
    mju_copy3(plant_->xfrc_applied + 6 * body_, force_n.data());
    mj_step2(m_, plant_.get());
    if (plantDiverged(plant_.get(), nv_))
      diverge(i, "the plant's state went bad (MuJoCo reset it)");
  }

  const Config& c_;
  const Assembly& a_;
  const SimulationRequest& request_;
  const mjModel* m_;
  const int nv_, site_, body_;
  Controller controller_;
  MjDataPtr plant_;
  Vec x_, u_;  // the plant's state, the clamped command
  const Vec &lower_, &upper_;  // the motors' limits
  const std::unique_ptr<DynamicsData> plant_state_;  // for the constraints at the plant's state
  std::vector<int> plant_sites_;                     // per frame of plant_state_
  const std::unique_ptr<ConstraintSet::Data> plant_constraints_;  // the families' scratch there
  Vec g_;
  Progress progress_;
  Simulation sim_;
  CycleRecord unkept_;  // the record of a cycle when none are kept
  std::array<long, 5> status_counts_{};
  size_t next_sample_ = 0;
};

Simulation simulateUnchecked(const Config& c, const Assembly& a,
                             const SimulationRequest& request) {
  return Loop(c, a, request).run();
}

// A MuJoCo error (say its stack overflows in a pile of contacts) is the
// model's, not the solver's: a failed run naming the model file.
Simulation simulate(const Config& c, const Assembly& a, const SimulationRequest& request) {
  try {
    return simulateUnchecked(c, a, request);
  } catch (const MujocoError& e) {
    throw std::runtime_error("model file " + c.model + ": MuJoCo error during the run: " +
                             e.what());
  }
}

}  // namespace

RunResult runClosedLoop(const Config& c, const Assembly& a, const RunOptions& options) {
  Stopwatch wall;
  const std::string label = runLabel(c);
  const double plant_dt = c.plant.timestep_s;
  SimulationRequest request;
  request.progress = options.progress;
  request.label = label;
  request.sample_cycles = evenlySpaced(0, cycleCount(c.duration_s, plant_dt), kSampledProblems);
  request.on_cycle = options.on_cycle;
  Simulation sim = simulate(c, a, request);
  // After the run, so that its timing does not share the machine with the loop's.
  nlohmann::json per_iteration_fit = perIterationFit(c, a, sim.problems);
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
    Simulation ref = simulate(nominal, a, nominal_request);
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
                      {"run", runIdentity(c)},
                      {"run_label", label},
                      {"cycles", sim.records.size()},
                      {"plant_timestep_s", plant_dt},
                      {"budget", sim.budget},
                      {"warmup", sim.warmup},
                      {"solve_status_counts", sim.status_counts},
                      {"feedback_used", sim.feedback_used},
                      {"per_iteration_fit", per_iteration_fit},
                      {"build", buildInfo()}});
  if (!reference_json.is_null()) run.metrics["reference_run"] = reference_json;
  const ConstraintSet constraints(c.ocp.constraints, a.arm->nv());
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

LoopOutcome runLoop(const Config& c, const Assembly& a, const RunOptions& options) {
  SimulationRequest request;
  request.progress = options.progress;
  request.label = runLabel(c);
  request.keep_records = false;
  request.on_cycle = options.on_cycle;
  Simulation sim = simulate(c, a, request);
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
