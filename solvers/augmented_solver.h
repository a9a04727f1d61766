// What agd-al and ddp-al share: an inner solver whose iterations run on the
// augmented Lagrangian of solvers/augmented_lagrangian.h, owned here with
// its multipliers and penalty. Inner::solve(ocp, t, budget, lagrangian) is
// the inner solver's augmented solve; without constraints the inner solver
// runs as it is.
#pragma once

#include "solvers/augmented_lagrangian.h"
#include "solvers/solver.h"

namespace mpc {

template <class Inner>
class AugmentedSolver : public Solver {
 public:
  explicit AugmentedSolver(int default_update_every) : al_(default_update_every) {}
  void setParameters(const nlohmann::json& params) override { al_.setParameters(params, inner_); }
  nlohmann::json parameters() const override {
    nlohmann::json j = inner_.parameters();
    al_.addParameters(j);
    return j;
  }
  std::vector<ParameterPart> parameterDocs() const override { return al_.parameterDocs(inner_); }
  const SolveResult& solve(const Ocp& ocp, Trajectory& trajectory,
                           const Budget& budget) override {
    if (ocp.constraints().empty()) return inner_.solve(ocp, trajectory, budget);
    al_.begin(ocp);
    const SolveResult& result = inner_.solve(ocp, trajectory, budget, &al_);
    al_.end();
    return result;
  }
  void reset() override {
    inner_.reset();
    al_.reset();
  }
  const std::vector<Mat>& feedbackGains() const override { return inner_.feedbackGains(); }

 private:
  Inner inner_;
  AugmentedLagrangian al_;
};

}  // namespace mpc
