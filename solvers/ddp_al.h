// ddp-al: the augmented Lagrangian of solvers/augmented_lagrangian.h around
// ddp-box's iterations (solvers/ddp_box.h, solvers/ddp.h): control bounds in
// the backward pass's box QP, the state and workspace constraints
// g(x_k) <= 0 on nodes 1..N through the penalty P_k, whose gradient and
// Gauss-Newton Hessian enter the Q-function at node k, and whose value the
// line search adds to J. An iteration is ddp-box's, plus the constraint
// Jacobians at the nodes where the penalty is active.
//
// Parameters (solver.params): the augmented Lagrangian's, with
// multiplier_update_every = 1 by default (DDP's iterate moves far in one
// iteration, and at 2 iterations per cycle an update every 4 would wait two
// cycles), and ddp's, passed to it.
//
// Budget: iterations count DDP iterations; the tolerance applies to the
// projected |dL/dU|. The trace and result record J, not L. Without
// constraints ddp-al is ddp-box.
#pragma once

#include "solvers/augmented_solver.h"
#include "solvers/ddp_box.h"

namespace mpc {

class DdpAlSolver : public AugmentedSolver<DdpBoxSolver> {
 public:
  DdpAlSolver() : AugmentedSolver(1) {}
  std::string name() const override { return "ddp-al"; }
};

}  // namespace mpc
