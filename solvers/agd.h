// AGD: the paper's gradient descent with ADAM on the single-shooting problem
// (adjoint gradient, constant step, no line search, nonlinear rollout).
//   m = b1 m + (1-b1) g,  v = b2 v + (1-b2) g.*g,
//   u -= alpha (m / (1 - b1^(k+2))) ./ (sqrt(v / (1 - b2^(k+2))) + eps)
// with k the iteration index within the current solve (the authors' k+2).
// Warm start: the trajectory's us are the initial guess, xs are re-rolled
// out from x0; the moments m, v carry over from the previous solve (the
// paper's MPC) unless reset_moments is set. reset(), or a change of the
// horizon, zeroes them.
//
// project_controls: projected ADAM for the OCP's control bounds
// (ocp.controlBounds()): the warm start and every step are clamped into the
// box, u <- clamp(u - alpha m^/(sqrt(v^) + eps)), and the convergence test
// reads the gradient projected onto the box. The moments keep the raw
// gradient, unchanged by the projection: ADAM's step is then the same
// function of the gradients as without bounds, and a joint held at its bound
// leaves it as soon as its gradient turns (its m follows the gradient at
// beta1's rate). Zeroing the moments at a bound was not measured. Without
// bounds in the OCP the option does nothing.
#pragma once

#include "solvers/solver.h"

namespace mpc {

class AgdSolver : public Solver {
 public:
  std::string name() const override { return "agd"; }
  void setParameters(const nlohmann::json& params) override;
  nlohmann::json parameters() const override;
  std::vector<ParameterPart> parameterDocs() const override;
  const SolveResult& solve(const Ocp& ocp, Trajectory& trajectory, const Budget& budget) override;
  // The same iterations on J + sum_k P_k, an extension's (problems/
  // objective.h; agd-al's augmented Lagrangian, begun on this OCP; null: J).
  // The trace and result record J and the norm of the extended gradient.
  const SolveResult& solve(const Ocp& ocp, Trajectory& trajectory, const Budget& budget,
                           ObjectiveExtension* extension);
  void reset() override;

 private:
  struct Settings {  // keys, defaults (the paper's) and bounds: agd.cpp's table
    double alpha, beta1, beta2, eps;
    bool reset_moments, project_controls;
  };
  static const FieldTable<Settings>& fields();
  Settings s_ = fields().defaults();
  std::vector<Vec> m_, v_, grad_, previous_us_;
  SolveResult result_;  // solve() returns it
};

}  // namespace mpc
