// DDP as robotics uses it, Crocoddyl's SolverDDP the reference behaviour, on
// the feasible single-shooting problem: Gauss-Newton cost Hessians, a Riccati
// backward pass with Quu + reg I factorised by LLT,
//   k = -Quu^-1 Qu,  K = -Quu^-1 Qux,
//   Vx = Qx + K^T Qu,  Vxx = Qxx + Qux^T K (+ reg I, as Crocoddyl does),
// a nonlinear forward rollout with the feedback gains,
//   x_hat_0 = x0,  u_k' = u_k + alpha k_k + K_k (x_hat_k - x_k),  x_hat_k+1 = f(x_hat_k, u_k'),
// and a backtracking line search over alpha = 1, 1/2, ... >= alpha_min that
// accepts when J - J' >= th_accept * expected(alpha),
//   expected(alpha) = -(alpha d1 + alpha^2 / 2 d2),  d1 = sum Qu.k,  d2 = sum k.Quu.k,
// or unconditionally when |d1| < th_grad (the model's improvement is below
// rounding, so the cost comparison would only measure noise).
//
// Regularisation: multiplied by reg_factor (up to reg_max) when Quu + reg I is
// not positive definite or the line search rejects every alpha, divided by it
// (down to reg_min) after an accepted step. Unlike Crocoddyl, which shrinks
// only after a full step and also grows after steps <= 0.01, every accepted
// step shrinks it. A failure with reg already at reg_max ends the solve with
// status Failed.
//
// Convergence is measured as for every other solver: |dJ/dU| from the OCP's
// adjoint gradient at the current iterate.
//
// ddp-box (solvers/ddp_box.h) is this solver with its node step replaced:
// nodeStep() below is the one place the two differ, with bounds() naming the
// box the forward pass clamps the trial controls into.
//
// ddp-al (solvers/ddp_al.h) runs ddp-box's iterations on J + sum_k P_k, an
// augmented Lagrangian's penalty on nodes 1..N (solvers/augmented_lagrangian.h):
// its gradient and Gauss-Newton Hessian join the nodes' lx and lxx in the
// backward pass, the line search compares J + P, the convergence test reads
// the augmented gradient, and the multipliers update after every iteration
// (their own rule says when).
//
// Warm start: the trajectory's us are the initial guess; its xs are ignored
// and re-rolled out from the OCP's x0. The regularisation carries over from
// one solve to the next (so an MPC loop keeps what the last solve learnt;
// Crocoddyl restarts from reg_min every solve); reset() and setParameters()
// restore reg_init.
//
// Outcomes: a trial rollout that is not finite is a rejected step, so the
// returned trajectory is the last accepted, finite one. Derivatives that are
// not finite end the solve as Diverged. If the warm start's own rollout is not
// finite there is nothing finite to return: status Diverged, us unchanged, xs
// that rollout.
#pragma once

#include <Eigen/Cholesky>

#include "solvers/solver.h"

namespace mpc {

class DdpSolver : public Solver {
 public:
  DdpSolver() = default;
  DdpSolver(const DdpSolver&) = delete;
  DdpSolver& operator=(const DdpSolver&) = delete;
  std::string name() const override { return "ddp"; }
  void setParameters(const nlohmann::json& params) override;
  nlohmann::json parameters() const override;
  std::vector<ParameterPart> parameterDocs() const override;
  // Throws std::invalid_argument when trajectory.us is not N controls of nu entries.
  const SolveResult& solve(const Ocp& ocp, Trajectory& trajectory, const Budget& budget) override;
  // The same iterations on J + sum_k P_k, an extension's (problems/
  // objective.h; ddp-al's augmented Lagrangian, begun on this OCP; null: J).
  // The trace and result record J and the extended gradient's norm.
  const SolveResult& solve(const Ocp& ocp, Trajectory& trajectory, const Budget& budget,
                           ObjectiveExtension* extension);
  void reset() override { reg_ = settings_.reg_init; }
  // N gains nu x nx from the last backward pass: at the returned iterate when
  // the solve converged, else at the iterate the last iteration started from.
  const std::vector<Mat>& feedbackGains() const override { return K_; }

 protected:
  // The step du = k + K dx of one node's quadratic model of the Q-function,
  // from Quu (regularised), Qu and Qux at the node's control u. ddp's is the
  // unconstrained minimiser, k = -Quu^-1 Qu, K = -Quu^-1 Qux, by one LLT.
  // Returns false when Quu is not positive definite. Sets clamped when a
  // constraint holds some direction of du: k is then not -Quu^-1 Qu, and the
  // backward pass takes the value function's general update.
  virtual bool nodeStep(const Ocp& ocp, const Vec& u, const Mat& Quu, const Vec& Qu,
                        const Mat& Qux, Vec& k, Mat& K, bool& clamped);
  // The control bounds the solver keeps: the warm start and every trial
  // control are clamped into them, and the convergence test reads the
  // gradient projected onto them (ddp: none).
  virtual const ControlBounds& bounds(const Ocp& ocp) const;

 private:
  struct Settings {  // keys, defaults and bounds: ddp.cpp's table
    double reg_init, reg_min, reg_max, reg_factor, th_accept, th_grad, alpha_min;
  };
  static const FieldTable<Settings>& fields();

  // Sizes the per-node storage for the OCP; allocates only when N, nx or nu change.
  void allocate(const Ocp& ocp);
  // Gains, Vx, Vxx, d1, d2 from the last calcDiff into d at t (and the
  // penalty's derivatives there); false when Quu + reg I is not positive
  // definite or the value function is not finite.
  bool backwardPass(const Ocp& ocp, const OcpData& d, const Trajectory& t,
                    ObjectiveExtension* extension);
  // Rolls the trial (xs_try_, us_try_) out from x0 along step alpha; returns
  // J + the penalty there, with J in trial_cost_.
  double forwardPass(const Ocp& ocp, OcpData& d, const Trajectory& t, double alpha,
                     ObjectiveExtension* extension);
  void increaseRegularisation();

  Settings settings_ = fields().defaults();
  double reg_ = settings_.reg_init;
  double d1_ = 0, d2_ = 0, trial_cost_ = 0;

  std::vector<Mat> K_, Vxx_;
  std::vector<Vec> k_, Vx_;
  std::vector<Vec> xs_try_, us_try_, grad_;
  // One node's Q-function and products, reused node after node.
  Mat Qxx_, Quu_, Qux_, fxT_Vxx_, fuT_Vxx_;
  Mat gains_;  // [K k] while they are solved for
  Vec Qx_, Qu_, Quu_k_, dx_;
  Eigen::LLT<Mat> Quu_llt_;
  SolveResult result_;  // solve() returns it
};

}  // namespace mpc
