#include "solvers/agd.h"

#include <cmath>
#include <limits>

#include "solvers/first_order.h"

namespace mpc {

const FieldTable<AgdSolver::Settings>& AgdSolver::fields() {
  using S = Settings;
  static const auto table =
      FieldTable<S>()
          .number("alpha", &S::alpha, 0.1, atLeast(0), "N m", "ADAM's constant step")
          .number("adam_beta1", &S::beta1, 0.8, below(0, 1), "", "ADAM's first-moment decay")
          .number("adam_beta2", &S::beta2, 0.8, below(0, 1), "", "ADAM's second-moment decay")
          .number("adam_eps", &S::eps, 1e-8, atLeast(0), "", "added to sqrt(v_hat)")
          .boolean("reset_moments", &S::reset_moments, false,
                   "zero the moments at every solve instead of carrying them over")
          .boolean("project_controls", &S::project_controls, false,
                   "clamp the warm start and every step into the `torque` constraint's bounds "
                   "(projected ADAM; the moments keep the raw gradient, solvers/agd.h); "
                   "converged when the gradient projected onto the box is below the tolerance");
  return table;
}

void AgdSolver::setParameters(const nlohmann::json& params) {
  s_ = fields().read(params, "solver.params");
}

nlohmann::json AgdSolver::parameters() const { return fields().write(s_); }

std::vector<ParameterPart> AgdSolver::parameterDocs() const { return {{"agd", fields().docs()}}; }

void AgdSolver::reset() {
  m_.clear();
  v_.clear();
}

const SolveResult& AgdSolver::solve(const Ocp& ocp, Trajectory& t, const Budget& budget) {
  return solve(ocp, t, budget, nullptr);
}

const SolveResult& AgdSolver::solve(const Ocp& ocp, Trajectory& t, const Budget& budget,
                                    ObjectiveExtension* extension) {
  OcpData& data = dataFor(ocp);
  SolveResult& result = result_;
  BudgetTracker tracker(budget, result);
  if (s_.reset_moments || static_cast<int>(m_.size()) != ocp.horizon()) reset();
  resizeControls(ocp, m_);
  resizeControls(ocp, v_);
  resizeControls(ocp, grad_);
  resizeControls(ocp, previous_us_);
  const ControlBounds& bounds = s_.project_controls ? ocp.controlBounds() : unbounded();
  for (Vec& u : t.us) clampToBounds(bounds, u);

  // The constraint values count as part of the rollout.
  const auto rollout = [&] {
    const double cost = timedRollout(ocp, data, t.us, t.xs, result.times);
    if (extension && std::isfinite(cost)) {
      Stopwatch clock;
      extension->evaluate(data, t.xs);
      result.times.rollout_us += clock.us();
    }
    return cost;
  };
  double cost = rollout();
  result.initial_cost = cost;
  double grad_norm = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(cost)) tracker.diverged();
  for (int k = 0; tracker.mayStart(); ++k) {
    grad_norm = timedGradient(ocp, data, t.xs, t.us, grad_, result.times, extension);
    if (bounds.enabled()) grad_norm = projectedGradientNorm(bounds, t.us, grad_);
    if (tracker.converged(grad_norm)) break;
    Stopwatch clock;
    const double m_scale = 1.0 / (1.0 - std::pow(s_.beta1, k + 2));
    const double v_scale = 1.0 / (1.0 - std::pow(s_.beta2, k + 2));
    for (int n = 0; n < ocp.horizon(); ++n) {
      m_[n] = s_.beta1 * m_[n] + (1 - s_.beta1) * grad_[n];
      v_[n] = s_.beta2 * v_[n] + (1 - s_.beta2) * grad_[n].cwiseAbs2();
      previous_us_[n] = t.us[n];
      t.us[n].array() -=
          s_.alpha * (m_scale * m_[n].array()) / ((v_scale * v_[n].array()).sqrt() + s_.eps);
      clampToBounds(bounds, t.us[n]);
    }
    result.times.algebra_us += clock.us();
    const double trial = rollout();
    if (!std::isfinite(trial)) {
      t.us.swap(previous_us_);
      cost = rollout();
      tracker.diverged();
      break;
    }
    cost = trial;
    tracker.record(cost, grad_norm);
    if (extension) extension->iterationDone(k);
  }
  tracker.finish(cost, grad_norm);
  return result;
}

}  // namespace mpc
