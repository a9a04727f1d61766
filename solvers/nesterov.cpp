#include "solvers/nesterov.h"

#include <cmath>
#include <limits>

#include "solvers/first_order.h"

namespace mpc {

const FieldTable<NesterovSolver::Settings>& NesterovSolver::fields() {
  using S = Settings;
  static const auto table =
      FieldTable<S>()
          .number("alpha", &S::alpha, 2e-3, atLeast(0), "", "the constant step")
          .choice("restart", &S::restart, Restart::Gradient,
                  {{"none", Restart::None},
                   {"function", Restart::Function},
                   {"gradient", Restart::Gradient}},
                  "adaptive restart: never, when J rises, or when grad J(y) . (u+ - u) > 0");
  return table;
}

void NesterovSolver::setParameters(const nlohmann::json& params) {
  s_ = fields().read(params, "solver.params");
}

nlohmann::json NesterovSolver::parameters() const { return fields().write(s_); }

std::vector<ParameterPart> NesterovSolver::parameterDocs() const {
  return {{"nesterov", fields().docs()}};
}

const SolveResult& NesterovSolver::solve(const Ocp& ocp, Trajectory& t, const Budget& budget) {
  OcpData& data = dataFor(ocp);
  SolveResult& result = result_;
  BudgetTracker tracker(budget, result);
  const int N = ocp.horizon();
  for (auto* v : {&grad_, &y_us_, &next_us_}) resizeControls(ocp, *v);
  y_xs_.resize(N + 1, ocp.initialState());
  next_xs_.resize(N + 1, ocp.initialState());

  double cost = timedRollout(ocp, data, t.us, t.xs, result.times);
  result.initial_cost = cost;
  double grad_norm = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(cost)) tracker.diverged();
  y_us_ = t.us;
  y_xs_ = t.xs;
  double y_cost = cost;
  double momentum_t = 1;
  while (tracker.mayStart()) {
    grad_norm = timedGradient(ocp, data, y_xs_, y_us_, grad_, result.times);
    if (tracker.converged(grad_norm)) {
      // The gradient that met the tolerance is y's, so y is the solution.
      t.us = y_us_;
      t.xs = y_xs_;
      cost = y_cost;
      break;
    }
    Stopwatch clock;
    for (int n = 0; n < N; ++n) next_us_[n] = y_us_[n] - s_.alpha * grad_[n];
    result.times.algebra_us += clock.lap();
    const double next_cost = timedRollout(ocp, data, next_us_, next_xs_, result.times);
    if (!std::isfinite(next_cost)) {
      tracker.diverged();
      break;
    }
    clock.lap();
    double progress = 0;  // grad J(y) . (u+ - u)
    for (int n = 0; n < N; ++n) progress += grad_[n].dot(next_us_[n] - t.us[n]);
    const bool restart = (s_.restart == Restart::Function && next_cost > cost) ||
                         (s_.restart == Restart::Gradient && progress > 0);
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
      y_cost = timedRollout(ocp, data, y_us_, y_xs_, result.times);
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
