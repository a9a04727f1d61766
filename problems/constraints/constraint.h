// One family of inequality constraints g(x) <= 0 on a node's state, in the
// manner of Crocoddyl's residual models: the value and its derivatives side
// by side, computed from the node's state and its DynamicsData (ee_pos and
// ee_jac at the state's q), writing only into the caller's storage.
//
// The families here constrain the state alone (joint positions, joint
// velocities, the end effector's position): dg/du = 0. Control bounds are a
// box on u, handled as bounds (problems/control_bounds.h), not as residuals.
#pragma once

#include "problems/dynamics.h"

namespace mpc {

using VecOut = Eigen::Ref<Eigen::VectorXd>;
using MatOut = Eigen::Ref<Eigen::MatrixXd>;

class ConstraintResidual {
 public:
  virtual ~ConstraintResidual() = default;
  // The family's name as configs/README.md spells it (constraints.<name>).
  virtual const char* name() const = 0;
  // Rows of g at every node.
  virtual int dim() const = 0;
  // g(x) into g (dim() entries); d holds ee_pos at x's q.
  virtual void calc(const DynamicsData& d, const VecRef& x, VecOut g) const = 0;
  // lx += (dg/dx)^T w, never forming dg/dx (the adjoint pass's use); d holds
  // ee_jac at x's q.
  virtual void addJacobianTransposeTimes(const DynamicsData& d, const VecRef& x, const VecRef& w,
                                         VecOut lx) const = 0;
  // dg/dx into gx (dim() x nx, every entry written); d holds ee_jac.
  virtual void jacobian(const DynamicsData& d, const VecRef& x, MatOut gx) const = 0;
};

}  // namespace mpc
