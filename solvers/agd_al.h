// agd-al: an augmented Lagrangian around AGD's iterations (solvers/agd.h),
// for the OCP's inequality constraints g(x_k) <= 0 on nodes 1..N
// (problems/constraints/constraint_set.h). ADAM minimises, over the
// single-shooting controls U, the PHR augmented Lagrangian
//   L(U) = J(U) + sum_{k=1..N} sum_i (1 / (2 mu)) (max(0, lambda_ki + mu g_ki)^2 - lambda_ki^2)
// whose gradient is J's with w_k = max(0, lambda_k + mu g_k) added to the
// nodes' lx as (dg/dx)^T w_k before the adjoint pass (Ocp::gradient's hook):
// the same rollout, adjoint and ADAM step as agd, one pass each.
//
// Updates, after every `multiplier_update_every` (M) inner iterations of a
// solve, at the iterate just rolled out:
//   multipliers  lambda_k <- max(0, lambda_k + mu g_k)
//   violation    c = max_{k,i} max(0, g_ki)
//   penalty      mu <- min(penalty_max, penalty_growth mu) when
//                c > violation_tolerance and c > violation_decrease c_prev
//                (the violation did not fall by that factor since the last
//                update); then c_prev <- c.
// Parameters (solver.params; the ADAM ones are agd's, passed to it):
//   penalty_initial        mu at the start and after a reset      (default 100)
//   penalty_max            the cap on mu                          (default 1e6)
//   penalty_growth         beta, mu's factor                      (default 10)
//   violation_decrease     the factor c must fall by per update   (default 0.25)
//   violation_tolerance    c at or below it never grows mu        (default 1e-4)
//   multiplier_update_every  M, inner iterations per update      (default 4)
//   reset_multipliers      start every solve from lambda = 0, mu = penalty_initial
//                          (default false: carried over)
//   alpha, adam_beta1, adam_beta2, adam_eps, reset_moments: agd's.
//
// MPC: lambda, mu and c_prev carry over between solves like ADAM's moments,
// node by node without a shift (the warm start's controls are not shifted
// either: a 1 ms cycle is a fraction of a node's dt). reset(), a change of
// the horizon or of the constraints' rows reset them, as reset_multipliers
// does every solve.
//
// Budget: iterations count inner (ADAM) iterations; the tolerance applies to
// |dL/dU|. The trace and result record J, not L. Without constraints agd-al
// is agd.
#pragma once

#include "solvers/agd.h"

namespace mpc {

class AgdAlSolver : public Solver, private AgdAugmentation {
 public:
  std::string name() const override { return "agd-al"; }
  void setParameters(const nlohmann::json& params) override;
  nlohmann::json parameters() const override;
  const SolveResult& solve(Ocp& ocp, Trajectory& trajectory, const Budget& budget) override;
  void reset() override;

  // Node k's multipliers (k = 1..N; empty before the first constrained solve).
  const std::vector<Vec>& multipliers() const { return lambda_; }
  double penalty() const { return mu_; }

 private:
  void rolledOut(const Ocp& ocp, const std::vector<Vec>& xs) override;
  void iterationDone(int iteration) override;
  void addStateGradient(int k, const DynamicsData& d, const VecRef& x, Vec& lx) const override;
  void updateWeights();

  struct Settings {
    double penalty_initial = 100, penalty_max = 1e6, penalty_growth = 10;
    double violation_decrease = 0.25, violation_tolerance = 1e-4;
    int update_every = 4;
    bool reset_multipliers = false;
  };
  Settings s_;
  AgdSolver inner_;
  const ConstraintSet* constraints_ = nullptr;  // the solving OCP's
  // Per node 0..N (node 0, the fixed initial state, stays unused).
  std::vector<Vec> lambda_, g_, weight_;
  std::vector<bool> active_;  // whether weight_[k] has a nonzero entry
  double mu_ = 0, previous_violation_ = 0;
};

}  // namespace mpc
