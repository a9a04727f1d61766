#include "solvers/gd.h"

#include <cmath>
#include <limits>

#include "solvers/first_order.h"

namespace mpc {

const FieldTable<GdSolver::Settings>& GdSolver::fields() {
  using S = Settings;
  static const auto table =
      FieldTable<S>()
          .number("alpha", &S::alpha, 2e-3, atLeast(0), "",
                  "the constant step (Armijo: the first trial step)")
          .boolean("armijo", &S::armijo, false,
                   "backtrack (halve) until J(u - a g) <= J(u) - `armijo_c` a |g|^2")
          .number("armijo_c", &S::armijo_c, 1e-4, in(0, 1), "", "the sufficient-decrease constant")
          .integer("max_backtracks", &S::max_backtracks, 30, 0, 100, "",
                   "halvings per iteration");
  return table;
}

void GdSolver::setParameters(const nlohmann::json& params) {
  s_ = fields().read(params, "solver.params");
}

nlohmann::json GdSolver::parameters() const { return fields().write(s_); }

std::vector<ParameterPart> GdSolver::parameterDocs() const { return {{"gd", fields().docs()}}; }

const SolveResult& GdSolver::solve(const Ocp& ocp, Trajectory& t, const Budget& budget) {
  OcpData& data = dataFor(ocp);
  SolveResult& result = result_;
  BudgetTracker tracker(budget, result);
  resizeControls(ocp, grad_);
  resizeControls(ocp, trial_us_);
  trial_xs_.resize(ocp.horizon() + 1, ocp.initialState());

  double cost = timedRollout(ocp, data, t.us, t.xs, result.times);
  result.initial_cost = cost;
  double grad_norm = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(cost)) tracker.diverged();
  while (tracker.mayStart()) {
    grad_norm = timedGradient(ocp, data, t.xs, t.us, grad_, result.times);
    if (tracker.converged(grad_norm)) break;
    bool accepted = false;
    double step = s_.alpha;
    for (int i = 0; i <= (s_.armijo ? s_.max_backtracks : 0) && !accepted; ++i, step *= 0.5) {
      Stopwatch clock;
      for (int n = 0; n < ocp.horizon(); ++n) trial_us_[n] = t.us[n] - step * grad_[n];
      result.times.algebra_us += clock.us();
      const double trial = timedRollout(ocp, data, trial_us_, trial_xs_, result.times);
      accepted = std::isfinite(trial) &&
                 (!s_.armijo || trial <= cost - s_.armijo_c * step * grad_norm * grad_norm);
      if (accepted) cost = trial;
    }
    if (!accepted) {
      // A constant step that blows up diverged; a backtracking search that
      // found no decrease has reached what this step rule can do.
      s_.armijo ? tracker.failed() : tracker.diverged();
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
