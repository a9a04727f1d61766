// The torque regularisation residual r = t .* (u - g(q)) around gravity
// compensation (t: per-entry weights). It depends on q only through g(q), so
// its gradient goes into the gravity-residual channel (CostDerivatives::lg):
// the adjoint gradient then takes its q-part from the provider's vjp as rho,
// with no dg/dq formed. Running nodes only (it needs u).
#pragma once

#include "problems/residual.h"
#include "problems/params.h"

namespace mpc {

class TorqueRegularisation : public Residual {
 public:
  explicit TorqueRegularisation(Vec weights);
  std::unique_ptr<ResidualData> createData() const override;
  nlohmann::json keys() const override;
  void calc(ResidualData& d, const NodePoint& p) const override;
  void jacobians(ResidualData& d, const NodePoint& p, Mat& rx, Mat& ru) const override;
  void addVjp(ResidualData& d, const NodePoint& p, double c, const VecRef& g,
              CostDerivatives& out) const override;
  void addGaussNewton(ResidualData& d, const NodePoint& p, double c,
                      CostDerivatives& out) const override;

 private:
  Vec t_;
};

// An ocp.costs entry's key: torque_w, nu entries >= 0 (default: the model's,
// ocp.weights.torque_w, else ones).
std::shared_ptr<const Residual> makeTorqueRegularisation(Params& keys, const TermContext& context);

}  // namespace mpc
