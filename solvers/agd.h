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

// What an outer loop around AGD's iterations adds to them (agd-al,
// solvers/agd_al.h): a penalty whose gradient the hook adds to the nodes'
// lx, told of every rollout (to evaluate the constraints there) and of every
// accepted iteration (to update its multipliers between them).
class AgdAugmentation : public StateGradientHook {
 public:
  // After every rollout of the solve: xs as rolled out, the nodes' data as
  // the rollout left it.
  virtual void rolledOut(const Ocp& ocp, const std::vector<Vec>& xs) = 0;
  // After iteration `iteration` (0-based, within the solve) was accepted and
  // its iterate rolled out.
  virtual void iterationDone(int iteration) = 0;

 protected:
  ~AgdAugmentation() = default;
};

class AgdSolver : public Solver {
 public:
  std::string name() const override { return "agd"; }
  void setParameters(const nlohmann::json& params) override;
  nlohmann::json parameters() const override;
  const SolveResult& solve(Ocp& ocp, Trajectory& trajectory, const Budget& budget) override;
  // The same iterations on J plus the augmentation's penalty (null: none).
  // The trace and result record J and the norm of the augmented gradient.
  const SolveResult& solve(Ocp& ocp, Trajectory& trajectory, const Budget& budget,
                           AgdAugmentation* augmentation);
  void reset() override;

 private:
  struct Settings {  // the defaults are the paper's
    double alpha = 0.1, beta1 = 0.8, beta2 = 0.8, eps = 1e-8;
    bool reset_moments = false;
    bool project_controls = false;
  };
  Settings s_;
  std::vector<Vec> m_, v_, grad_, previous_us_;
  SolveResult result_;  // solve() returns it
};

}  // namespace mpc
