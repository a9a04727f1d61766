// The PHR augmented Lagrangian of the OCP's inequality constraints
// g(x_k) <= 0 on nodes 1..N (problems/constraints/constraint_set.h): the
// multipliers, the penalty and their updates, shared by agd-al (around
// AGD's iterations) and ddp-al (around ddp-box's). The solver minimises over
// the controls
//   L(U) = J(U) + sum_{k=1..N} P_k,
//   P_k = sum_i (1 / (2 mu)) (max(0, lambda_ki + mu g_ki)^2 - lambda_ki^2),
// whose gradient adds (dg/dx)^T w_k to node k's lx, w_k = max(0, lambda_k + mu g_k),
// and whose Gauss-Newton Hessian adds mu (dg/dx)^T (dg/dx) over the rows with w > 0.
//
// Updates, after every `multiplier_update_every` (M) iterations of a solve,
// at the iterate just evaluated:
//   multipliers  lambda_k <- max(0, lambda_k + mu g_k)
//   violation    c = max_{k,i} max(0, g_ki)
//   penalty      mu <- min(penalty_max, penalty_growth mu) when
//                c > violation_tolerance and c > violation_decrease c_prev
//                (the violation did not fall by that factor since the last
//                update); then c_prev <- c.
// Parameters (solver.params): the table in augmented_lagrangian.cpp declares
// each key above with its default and bounds; multiplier_update_every's
// default is the solver's.
//
// MPC: lambda, mu and c_prev carry over between solves like ADAM's moments,
// node by node without a shift (the warm start's controls are not shifted
// either: a 1 ms cycle is a fraction of a node's dt). reset(), a change of
// the horizon or of the constraints' rows reset them, as reset_multipliers
// does every solve. Nothing allocates after the first solve.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "problems/ocp.h"
#include "solvers/solver.h"

namespace mpc {

class AugmentedLagrangian : public ObjectiveExtension {
 public:
  explicit AugmentedLagrangian(int default_update_every);

  // Reads the keys above from params and gives the rest to the inner
  // solver; throws std::invalid_argument naming a bad or unknown key.
  // Nothing changes unless all are valid.
  void setParameters(const nlohmann::json& params, Solver& inner);
  // The keys above with their values, added to the inner solver's.
  void addParameters(nlohmann::json& params) const;
  // The inner solver's parts, then this one's.
  std::vector<ParameterPart> parameterDocs(const Solver& inner) const;
  void reset() { lambda_.clear(); }

  // Before a solve on the OCP with constraints: sizes or resets the
  // multipliers as above. Until end() the OCP must outlive this.
  void begin(const Ocp& ocp);
  void end() { constraints_ = nullptr; }

  // The extension (problems/objective.h) P_k above: evaluate computes g and
  // the weights at the iterate; iterationDone makes the updates above when
  // M divides iteration + 1; the state gradient is (dg/dx)^T w_k, the
  // Gauss-Newton Hessian mu (dg/dx)^T (dg/dx) over node k's rows with w > 0.
  double evaluate(const OcpData& data, const std::vector<Vec>& xs) override;
  double iterationDone(int iteration) override;
  double trialValue(int k, const DynamicsData& d, const VecRef& x) override;
  void addStateGradient(int k, const DynamicsData& d, const VecRef& x, Vec& lx) override;
  void addGaussNewton(int k, const DynamicsData& d, const VecRef& x, Vec& lx, Mat& lxx) override;

  // Node k's multipliers (k = 1..N; empty before the first constrained solve).
  const std::vector<Vec>& multipliers() const { return lambda_; }
  double penalty() const { return mu_; }

 private:
  double updateWeights();  // w_k from lambda, mu and g; returns sum_k P_k (and keeps it)

  struct Settings {  // keys, defaults and bounds: the table of fields_
    double penalty_initial, penalty_max, penalty_growth;
    double violation_decrease, violation_tolerance;
    int update_every;
    bool reset_multipliers;
  };
  static FieldTable<Settings> fields(int default_update_every);
  FieldTable<Settings> fields_;
  Settings s_;
  const ConstraintSet* constraints_ = nullptr;  // the solving OCP's
  // The families' scratch, for the frames of the OCP of that id (Ocp::familyFrames).
  std::unique_ptr<ConstraintSet::Data> scratch_;
  std::uint64_t scratch_ocp_ = 0;
  // Per node 0..N (node 0, the fixed initial state, stays unused).
  std::vector<Vec> lambda_, g_, weight_;
  std::vector<bool> active_;  // whether weight_[k] has a nonzero entry
  Vec g_trial_;
  Mat jacobian_;
  double mu_ = 0, previous_violation_ = 0, penalty_sum_ = 0;
};

}  // namespace mpc
