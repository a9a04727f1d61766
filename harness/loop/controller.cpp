#include "harness/loop/controller.h"

#include <cmath>
#include <stdexcept>

#include "harness/loop/scenario.h"
#include "solvers/budget.h"
#include "solvers/registry.h"

namespace mpc {

Controller::Controller(const Config& c, const Assembly& a, const SolverConfig& solver)
    : task_(c.task),
      solver_config_(solver),
      ocp_(a.dynamics, c.ocp),
      scoring_(ocp_.createData()),
      solver_(makeSolver(solver.name, solver.params)) {
  // The budget of a cycle's solve and its deadline per mode (configs/README.md,
  // deadlines): iterations are never late in effect (the deadline, the cycle,
  // only counts misses); wall_clock stops the solve at its deadline;
  // equal_compute runs a count fitted to its wall_us, due by that time.
  const BudgetConfig& b = solver.budget;
  budget_ = Budget{b.iterations, 0, b.tolerance};
  deadline_us_ = c.plant.timestep_s * 1e6;  // the control cycle
  if (b.mode == BudgetMode::WallClock) budget_.wall_us = deadline_us_ = b.wall_us;
  if (b.mode == BudgetMode::EqualCompute) {
    deadline_us_ = b.wall_us;
    budget_.iterations = 0;  // until setIterations: no count is fitted yet
  }
  timed_ = b.mode != BudgetMode::Iterations;
  const int nv = ocp_.nu();
  delivered_K_ = Mat::Zero(nv, 2 * nv);
  u_.resize(nv);
  dx_.resize(2 * nv);
}

const SolveResult* Controller::reset(const VecRef& x0) {
  ocp_.setInitialState(x0);
  setNodeTargets(ocp_, task_, 0.0);
  trajectory_ = Trajectory::constant(ocp_, ocp_.gravity(*scoring_, x0.head(ocp_.nu())));
  solver_->reset();
  result_ = nullptr;
  started_ = true;
  feedback_used_ = false;
  const SolveResult* warmup = nullptr;
  if (solver_config_.warmup_iterations > 0)
    warmup = &solve(
        Budget{solver_config_.warmup_iterations, 0, solver_config_.warmup_tolerance});
  deliver();
  return warmup;
}

void Controller::setIterations(int iterations) {
  if (solver_config_.budget.mode != BudgetMode::EqualCompute)
    throw std::logic_error("Controller::setIterations: the budget mode is " +
                           std::string(toString(solver_config_.budget.mode)) +
                           ", not equal_compute");
  if (iterations < 1)
    throw std::invalid_argument("Controller::setIterations: needs at least 1 iteration (got " +
                                std::to_string(iterations) + ")");
  budget_.iterations = iterations;
}

const Vec& Controller::update(double t, const VecRef& x) {
  if (!started_) throw std::logic_error("Controller::update before reset()");
  if (budget_.iterations < 1)
    throw std::logic_error("Controller::update: equal_compute without a calibrated count");
  if (!std::isfinite(t))
    throw std::invalid_argument("Controller::update: the time is not finite");
  ocp_.setInitialState(x);  // throws invalid_argument on a bad size or a non-finite x
  setNodeTargets(ocp_, task_, t);
  const SolveResult& result = solve(budget_);
  const bool diverged = result.status == SolveStatus::Diverged;
  const bool late = timed_ && missedDeadline();
  if (!late && !diverged) deliver();
  u_ = delivered_u0_;
  if (delivered_has_gains_) {
    dx_ = x - delivered_x0_;
    u_.noalias() += delivered_K_ * dx_;
  }
  if (late && !diverged) deliver();
  return u_;
}

void Controller::pose(const SampledProblem& p) {
  ocp_.setInitialState(p.x0);
  setNodeTargets(ocp_, task_, p.t_s);
  trajectory_ = p.warm;
  solver_->reset();
}

const SolveResult& Controller::solve(const Budget& budget) {
  Stopwatch clock;
  result_ = &solver_->solve(ocp_, trajectory_, budget);
  solve_us_ = clock.us();
  return *result_;
}

const SolveResult& Controller::lastSolve() const {
  if (!result_) throw std::logic_error("Controller: no solve yet");
  return *result_;
}

double Controller::solveUs() const {
  lastSolve();  // the same check
  return solve_us_;
}

TermValues Controller::runningCost(const VecRef& x, const VecRef& u) {
  return ocp_.runningTerms(*scoring_, x, u);
}

void Controller::deliver() {
  delivered_u0_ = trajectory_.us[0];
  delivered_x0_ = trajectory_.xs[0];
  const std::vector<Mat>& gains = solver_->feedbackGains();
  delivered_has_gains_ = solver_config_.feedback && !gains.empty();
  if (delivered_has_gains_) delivered_K_ = gains[0];
  feedback_used_ = feedback_used_ || delivered_has_gains_;
}

}  // namespace mpc
