// The state regularisation residual r = s .* (x - x_ref) (s: per-entry
// weights, x_ref the OCP's reference state).
#pragma once

#include "problems/residual.h"
#include "problems/params.h"

namespace mpc {

class StateRegularisation : public Residual {
 public:
  StateRegularisation(Vec weights, Vec x_ref);
  nlohmann::json keys() const override;
  void calc(ResidualData& d, const NodePoint& p) const override;
  void jacobians(ResidualData& d, const NodePoint& p, Mat& rx, Mat& ru) const override;
  void addVjp(ResidualData& d, const NodePoint& p, double c, const VecRef& g,
              CostDerivatives& out) const override;
  void addGaussNewton(ResidualData& d, const NodePoint& p, double c,
                      CostDerivatives& out) const override;

 private:
  Vec s_, x_ref_;
};

// An ocp.costs entry's key: state_w, nx entries >= 0 (default: the model's,
// ocp.weights.state_w).
std::shared_ptr<const Residual> makeStateRegularisation(Params& keys, const TermContext& context);

}  // namespace mpc
