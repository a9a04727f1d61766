// agd-al: the augmented Lagrangian of solvers/augmented_lagrangian.h around
// AGD's iterations (solvers/agd.h), for the OCP's inequality constraints
// g(x_k) <= 0 on nodes 1..N. ADAM minimises the single-shooting problem's
// L(U) = J(U) + sum_k P_k: the penalty's gradient enters the nodes' lx before
// the adjoint pass (Ocp::gradient's extension), so an iteration is agd's rollout,
// adjoint and ADAM step, one pass each.
//
// Parameters (solver.params): the augmented Lagrangian's, with
// multiplier_update_every = 4 by default, and agd's, passed to it.
//
// Budget: iterations count inner (ADAM) iterations; the tolerance applies to
// |dL/dU|. The trace and result record J, not L. Without constraints agd-al
// is agd.
#pragma once

#include "solvers/agd.h"
#include "solvers/augmented_solver.h"

namespace mpc {

class AgdAlSolver : public AugmentedSolver<AgdSolver> {
 public:
  AgdAlSolver() : AugmentedSolver(4) {}
  std::string name() const override { return "agd-al"; }
};

}  // namespace mpc
