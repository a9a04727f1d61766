// ddp-box: DDP with control bounds lower <= u_k <= upper (the OCP's
// controlBounds()), Crocoddyl's SolverBoxDDP (Mastalli et al. 2020, after
// Tassa et al. 2014): every piece of ddp (solvers/ddp.h) but the node step.
// Node k's step minimises the Q-function's quadratic model over the box,
//   min_du  Qu.du + du.Quu.du / 2   s.t.  lower - u_k <= du <= upper - u_k,
// by projected Newton (Bertsekas 1982; Crocoddyl's BoxQP): from the
// unconstrained step clamped into the box, a direction is clamped when it sits on a bound with the
// gradient pushing out; Newton on the free block, a projected backtracking
// line search (alpha = 1, 1/2, ... >= 2^-10, Armijo with 0.1), until the
// free gradient's norm is below 1e-9, no step is accepted, or 100 iterations. The feedforward is the
// QP's solution; the gains are K_f = -Quu_ff^-1 Qux_f on the free rows and
// zero on the clamped ones (a clamped torque does not respond to dx).
// When -Quu^-1 Qu already lies in the box it is the QP's solution and is
// used as is, so without active bounds ddp-box's iterates are ddp's, bit for
// bit. The forward pass clamps every trial control into the box (the
// feedback may push it out), so every iterate is feasible; the warm start
// is clamped before the first rollout. Convergence reads the gradient
// projected onto the box. Without bounds in the OCP it is ddp.
//
// The free block is factorised in place of Quu with the clamped rows and
// columns replaced by the identity (and zero right-hand sides), so the
// factorisation keeps its size and nothing allocates.
#pragma once

#include "solvers/ddp.h"

namespace mpc {

class DdpBoxSolver : public DdpSolver {
 public:
  // ddp's parameters; the QP's are Crocoddyl's BoxQP defaults, fixed.
  std::string name() const override { return "ddp-box"; }

 protected:
  bool nodeStep(const Ocp& ocp, const Vec& u, const Mat& Quu, const Vec& Qu, const Mat& Qux,
                Vec& k, Mat& K, bool& clamped) override;
  const ControlBounds& bounds(const Ocp& ocp) const override { return ocp.controlBounds(); }

 private:
  // Marks free_ at x_ from the QP's gradient g_ and factorises the free
  // block; false when it is not positive definite.
  bool factoriseFree(const Mat& Quu);
  double qpValue(const Mat& Quu, const Vec& Qu, const Vec& x);

  Vec lower_, upper_, x_, g_, dx_, x_try_, Hx_;
  Eigen::Matrix<bool, Eigen::Dynamic, 1> free_;
  Mat H_free_, rhs_;
  Eigen::LLT<Mat> llt_;
};

}  // namespace mpc
