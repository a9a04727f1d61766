// The joint-velocity regularisation residual r = s .* v (s: per-joint
// weights): damps the motion the tracking term asks for, in every node
// (running and terminal), without pulling the configuration anywhere.
#pragma once

#include "problems/residual.h"
#include "problems/params.h"

namespace mpc {

class JointVelocity : public Residual {
 public:
  explicit JointVelocity(Vec weights);
  nlohmann::json keys() const override;
  void calc(ResidualData& d, const NodePoint& p) const override;
  void jacobians(ResidualData& d, const NodePoint& p, Mat& rx, Mat& ru) const override;
  void addVjp(ResidualData& d, const NodePoint& p, double c, const VecRef& g,
              CostDerivatives& out) const override;
  void addGaussNewton(ResidualData& d, const NodePoint& p, double c,
                      CostDerivatives& out) const override;

 private:
  Vec s_;
};

// An ocp.costs entry's key: velocity_w, nv entries >= 0 (default ones).
std::shared_ptr<const Residual> makeJointVelocity(Params& keys, const TermContext& context);

}  // namespace mpc
