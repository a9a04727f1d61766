#include "solvers/nesterov.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "solvers/first_order.h"
#include "problems/params.h"

namespace mpc {

namespace {
const char* restartName(NesterovSolver::Restart r) {
  switch (r) {
    case NesterovSolver::Restart::None: return "none";
    case NesterovSolver::Restart::Function: return "function";
    case NesterovSolver::Restart::Gradient: return "gradient";
  }
  return "none";
}
}  // namespace

void NesterovSolver::setParameters(const nlohmann::json& params) {
  Params p(params, "solver.params");
  // Assigned only when every parameter is valid.
  const double alpha =
      p.number("alpha", kDefaultAlpha, 0, std::numeric_limits<double>::infinity());
  const std::string name = p.string("restart", "gradient");
  Restart restart;
  if (name == "none") restart = Restart::None;
  else if (name == "function") restart = Restart::Function;
  else if (name == "gradient") restart = Restart::Gradient;
  else
    throw std::invalid_argument(p.keyPath("restart") +
                                ": must be \"none\", \"function\" or \"gradient\" (got \"" +
                                name + "\")");
  p.finish();
  alpha_ = alpha;
  restart_ = restart;
}

nlohmann::json NesterovSolver::parameters() const {
  return {{"alpha", alpha_}, {"restart", restartName(restart_)}};
}

const SolveResult& NesterovSolver::solve(Ocp& ocp, Trajectory& t, const Budget& budget) {
  SolveResult& result = result_;
  BudgetTracker tracker(budget, result);
  const int N = ocp.horizon();
  for (auto* v : {&grad_, &y_us_, &next_us_}) resizeControls(ocp, *v);
  y_xs_.resize(N + 1, ocp.initialState());
  next_xs_.resize(N + 1, ocp.initialState());

  double cost = timedRollout(ocp, t.us, t.xs, result.times);
  result.initial_cost = cost;
  double grad_norm = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(cost)) tracker.diverged();
  y_us_ = t.us;
  y_xs_ = t.xs;
  double y_cost = cost;
  double momentum_t = 1;
  while (tracker.mayStart()) {
    grad_norm = timedGradient(ocp, y_xs_, y_us_, grad_, result.times);
    if (tracker.converged(grad_norm)) {
      // The gradient that met the tolerance is y's, so y is the solution.
      t.us = y_us_;
      t.xs = y_xs_;
      cost = y_cost;
      break;
    }
    Stopwatch clock;
    for (int n = 0; n < N; ++n) next_us_[n] = y_us_[n] - alpha_ * grad_[n];
    result.times.algebra_us += clock.lap();
    const double next_cost = timedRollout(ocp, next_us_, next_xs_, result.times);
    if (!std::isfinite(next_cost)) {
      tracker.diverged();
      break;
    }
    clock.lap();
    double progress = 0;  // grad J(y) . (u+ - u)
    for (int n = 0; n < N; ++n) progress += grad_[n].dot(next_us_[n] - t.us[n]);
    const bool restart = (restart_ == Restart::Function && next_cost > cost) ||
                         (restart_ == Restart::Gradient && progress > 0);
    double beta = 0;
    if (restart) {
      momentum_t = 1;
    } else {
      const double next_t = 0.5 * (1 + std::sqrt(1 + 4 * momentum_t * momentum_t));
      beta = (momentum_t - 1) / next_t;
      momentum_t = next_t;
    }
    for (int n = 0; n < N; ++n) y_us_[n] = next_us_[n] + beta * (next_us_[n] - t.us[n]);
    t.us.swap(next_us_);
    t.xs.swap(next_xs_);
    cost = next_cost;
    result.times.algebra_us += clock.us();
    if (beta == 0) {
      y_xs_ = t.xs;
      y_cost = cost;
    } else {
      y_cost = timedRollout(ocp, y_us_, y_xs_, result.times);
      if (!std::isfinite(y_cost)) {
        // An extrapolation that does not roll out: restart from u+.
        y_us_ = t.us;
        y_xs_ = t.xs;
        y_cost = cost;
        momentum_t = 1;
      }
    }
    tracker.record(cost, grad_norm);
  }
  tracker.finish(cost, grad_norm);
  return result;
}

}  // namespace mpc
