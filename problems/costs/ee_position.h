// The end-effector position residual r = p_ee(q) - p_k, p_k the node's target
// (the task's tracking term).
#pragma once

#include "problems/costs/residual.h"

namespace mpc {

class EePosition : public Residual {
 public:
  EePosition();
  std::unique_ptr<ResidualData> createData() const override;
  // The node's target, in data this residual created.
  static void setTarget(ResidualData& d, const Eigen::Vector3d& p);
  static const Eigen::Vector3d& target(const ResidualData& d);

  void calc(ResidualData& d, const NodePoint& p) const override;
  void jacobians(ResidualData& d, const NodePoint& p, Mat& rx, Mat& ru) const override;
  void addVjp(ResidualData& d, const NodePoint& p, double c, const Vec& g,
              CostDerivatives& out) const override;
  void addGaussNewton(ResidualData& d, const NodePoint& p, double c,
                      CostDerivatives& out) const override;
};

}  // namespace mpc
