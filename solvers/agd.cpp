#include "solvers/agd.h"

#include <cmath>
#include <limits>

#include "solvers/first_order.h"
#include "solvers/params.h"

namespace mpc {

void AgdSolver::setParameters(const nlohmann::json& params) {
  Params p(params, "solver.params");
  const double inf = std::numeric_limits<double>::infinity();
  alpha_ = p.number("alpha", 0.1, 0, inf);
  beta1_ = p.number("adam_beta1", 0.8, 0, 1 - 1e-12);
  beta2_ = p.number("adam_beta2", 0.8, 0, 1 - 1e-12);
  eps_ = p.number("adam_eps", 1e-8, 0, inf);
  reset_moments_ = p.boolean("reset_moments", false);
  p.finish();
}

nlohmann::json AgdSolver::parameters() const {
  return {{"alpha", alpha_},
          {"adam_beta1", beta1_},
          {"adam_beta2", beta2_},
          {"adam_eps", eps_},
          {"reset_moments", reset_moments_}};
}

void AgdSolver::reset() {
  m_.clear();
  v_.clear();
}

SolveResult AgdSolver::solve(Ocp& ocp, Trajectory& t, const Budget& budget) {
  SolveResult result;
  BudgetTracker tracker(budget, result);
  if (reset_moments_ || static_cast<int>(m_.size()) != ocp.horizon()) reset();
  resizeControls(ocp, m_);
  resizeControls(ocp, v_);
  resizeControls(ocp, grad_);
  resizeControls(ocp, previous_us_);

  double cost = timedRollout(ocp, t.us, t.xs, result.times);
  result.initial_cost = cost;
  double grad_norm = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(cost)) tracker.diverged();
  for (int k = 0; tracker.mayStart(); ++k) {
    grad_norm = timedGradient(ocp, t.xs, t.us, grad_, result.times);
    if (tracker.converged(grad_norm)) break;
    Stopwatch clock;
    const double m_scale = 1.0 / (1.0 - std::pow(beta1_, k + 2));
    const double v_scale = 1.0 / (1.0 - std::pow(beta2_, k + 2));
    for (int n = 0; n < ocp.horizon(); ++n) {
      m_[n] = beta1_ * m_[n] + (1 - beta1_) * grad_[n];
      v_[n] = beta2_ * v_[n] + (1 - beta2_) * grad_[n].cwiseAbs2();
      previous_us_[n] = t.us[n];
      t.us[n].array() -=
          alpha_ * (m_scale * m_[n].array()) / ((v_scale * v_[n].array()).sqrt() + eps_);
    }
    result.times.algebra_us += clock.us();
    const double trial = timedRollout(ocp, t.us, t.xs, result.times);
    if (!std::isfinite(trial)) {
      t.us.swap(previous_us_);
      cost = timedRollout(ocp, t.us, t.xs, result.times);
      tracker.diverged();
      break;
    }
    cost = trial;
    tracker.record(cost, grad_norm);
  }
  tracker.finish(cost, grad_norm);
  return result;
}

}  // namespace mpc
