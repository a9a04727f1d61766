// The MPC controller between a plant and a solver, as MuJoCo MPC's agent is
// to its planner: the solver only optimises; the controller owns the OCP, the
// warm start carried from cycle to cycle, the task's node targets, the
// budget and the deadline rule that decides which solution the plant gets
// (configs/README.md, "The control cycle"). The closed loop (and through it
// the soak), the calibration's timed solves and the open-loop comparison all
// run their solvers through one.
#pragma once

#include <memory>

#include "harness/loop/assembly.h"
#include "harness/loop/settings.h"
#include "solvers/solver.h"

namespace mpc {

// One control cycle's problem: the node targets and weights follow from the
// task at the cycle time, the initial state is the one measured, the warm
// start the one the loop's solver had.
struct SampledProblem {
  double t_s = 0;
  Vec x0;
  Trajectory warm;
};

class Controller {
 public:
  // The OCP of config over assembly's provider, and the solver (solver: the
  // one to run, config.solver by default). Throws std::invalid_argument on an
  // unknown solver or a bad parameter (makeSolver's). Nothing is solved until
  // reset() or pose().
  Controller(const Config& config, const Assembly& assembly, const SolverConfig& solver);
  Controller(const Config& config, const Assembly& assembly)
      : Controller(config, assembly, config.solver) {}

  // Starts over from x0, the arm at rest where it starts: the targets at
  // t = 0, u = g(q0) on every node, the solver's carried state forgotten,
  // then the warm-up solve (solver.warmup_iterations to warmup_tolerance)
  // unless warmup_iterations is 0. Its solution is delivered: the plant holds
  // delivered() until the first update. Returns the warm-up's result,
  // nullptr when it was skipped. A run after reset() repeats the first.
  const SolveResult* reset(const VecRef& x0);

  // equal_compute: the per-cycle count fitted to budget.wall_us
  // (harness/loop/calibration.h); update() throws until it is set. Throws
  // std::invalid_argument when iterations < 1, std::logic_error in another mode.
  void setIterations(int iterations);

  // One MPC cycle at time t from the measured state x: the node targets at
  // t, x as the initial state, one solve from the warm start within the
  // budget, and the torque the plant gets: u0 of the delivered solution,
  // plus K0 (x - x0) when solver.feedback is set and the solver has gains.
  // The solution is delivered at once when its solve met the deadline; in
  // the timed modes a late one is delivered after this cycle's torque (a
  // cycle late, as a real-time driver would), and a diverged one never. The
  // reference is valid until the next update. Allocates nothing. Throws
  // std::logic_error before reset() or, in equal_compute, setIterations();
  // std::invalid_argument when t or x is not finite or x is not nx long.
  const Vec& update(double t, const VecRef& x);

  // What a timed solve repeats (harness/loop/calibration.h): the sampled problem
  // posed from a reset solver state, without a warm-up and without
  // delivering; then solve() under a budget of the caller's.
  void pose(const SampledProblem& problem);
  const SolveResult& solve(const Budget& budget);

  // Of the last solve (update, solve or the warm-up); throw std::logic_error
  // before the first. The result is the solver's, overwritten by the next.
  const SolveResult& lastSolve() const;
  double solveUs() const;
  bool missedDeadline() const { return solveUs() > deadline_us_; }

  // The running cost's terms for the plant's state and applied torque (what
  // the metrics report), with the targets and weights of the last update's
  // node 0: the task's at that cycle's time.
  TermValues runningCost(const VecRef& x, const VecRef& u);

  const Budget& budget() const { return budget_; }
  // A solve over it is late: the cycle (iterations), wall_us (the timed modes).
  double deadlineUs() const { return deadline_us_; }
  // u0 of the solution delivered last.
  const Vec& delivered() const { return delivered_u0_; }
  // Whether a delivered solution has carried feedback gains since reset().
  bool feedbackUsed() const { return feedback_used_; }
  // The warm start of the next solve (the last solution).
  const Trajectory& trajectory() const { return trajectory_; }
  const Ocp& ocp() const { return ocp_; }
  const Solver& solver() const { return *solver_; }

 private:
  void deliver();

  const TaskConfig task_;
  const SolverConfig solver_config_;
  Ocp ocp_;
  std::unique_ptr<OcpData> scoring_;  // the controller's own: g(q0) and the running cost
  std::unique_ptr<Solver> solver_;
  Trajectory trajectory_;
  Budget budget_;
  double deadline_us_;
  bool timed_;  // a late solution is delivered a cycle late
  bool started_ = false;
  const SolveResult* result_ = nullptr;
  double solve_us_ = 0;
  // The solution delivered to the plant: its u0, x0 and gains.
  Vec delivered_u0_, delivered_x0_;
  Mat delivered_K_;
  bool delivered_has_gains_ = false;
  bool feedback_used_ = false;
  Vec u_, dx_;  // update()'s torque and x - x0, sized once
};

}  // namespace mpc
