// The state regularisation residual r = s .* (x - x_ref) (s: per-entry weights).
#pragma once

#include "problems/costs/residual.h"

namespace mpc {

class StateRegularisation : public Residual {
 public:
  StateRegularisation(Vec weights, Vec x_ref);
  void calc(ResidualData& d, const NodePoint& p) const override;
  void jacobians(ResidualData& d, const NodePoint& p, Mat& rx, Mat& ru) const override;
  void addVjp(ResidualData& d, const NodePoint& p, double c, const Vec& g,
              CostDerivatives& out) const override;
  void addGaussNewton(ResidualData& d, const NodePoint& p, double c,
                      CostDerivatives& out) const override;

 private:
  Vec s_, x_ref_;
};

}  // namespace mpc
