#include "solvers/gd.h"

#include <cmath>
#include <limits>

#include "solvers/first_order.h"
#include "solvers/params.h"

namespace mpc {

void GdSolver::setParameters(const nlohmann::json& params) {
  Params p(params, "solver.params");
  alpha_ = p.number("alpha", 2e-3, 0, std::numeric_limits<double>::infinity());
  armijo_ = p.boolean("armijo", false);
  armijo_c_ = p.number("armijo_c", 1e-4, 0, 1);
  max_backtracks_ = p.integer("max_backtracks", 30, 0, 100);
  p.finish();
}

nlohmann::json GdSolver::parameters() const {
  return {{"alpha", alpha_},
          {"armijo", armijo_},
          {"armijo_c", armijo_c_},
          {"max_backtracks", max_backtracks_}};
}

SolveResult GdSolver::solve(Ocp& ocp, Trajectory& t, const Budget& budget) {
  SolveResult result;
  BudgetTracker tracker(budget, result);
  resizeControls(ocp, grad_);
  resizeControls(ocp, trial_us_);
  trial_xs_.resize(ocp.horizon() + 1, ocp.initialState());

  double cost = timedRollout(ocp, t.us, t.xs, result.times);
  result.initial_cost = cost;
  double grad_norm = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(cost)) tracker.diverged();
  while (tracker.mayStart()) {
    grad_norm = timedGradient(ocp, t.xs, t.us, grad_, result.times);
    if (tracker.converged(grad_norm)) break;
    bool accepted = false;
    double step = alpha_;
    for (int i = 0; i <= (armijo_ ? max_backtracks_ : 0) && !accepted; ++i, step *= 0.5) {
      Stopwatch clock;
      for (int n = 0; n < ocp.horizon(); ++n) trial_us_[n] = t.us[n] - step * grad_[n];
      result.times.algebra_us += clock.us();
      const double trial = timedRollout(ocp, trial_us_, trial_xs_, result.times);
      accepted = std::isfinite(trial) &&
                 (!armijo_ || trial <= cost - armijo_c_ * step * grad_norm * grad_norm);
      if (accepted) cost = trial;
    }
    if (!accepted) {
      // A constant step that blows up diverged; a backtracking search that
      // found no decrease has reached what this step rule can do.
      armijo_ ? tracker.failed() : tracker.diverged();
      break;
    }
    t.us.swap(trial_us_);
    t.xs.swap(trial_xs_);
    tracker.record(cost, grad_norm);
  }
  tracker.finish(cost, grad_norm);
  return result;
}

}  // namespace mpc
