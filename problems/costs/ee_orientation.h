// The end-effector orientation residual r = log(R_k^T R(q)) in so(3), R(q)
// the site's rotation (world from site) and R_k the node's reference, with
// the rotation vector's angle |r| in [0, pi]. Its Jacobian is
//   dr/dq = J_r^{-1}(r) R^T J_w,
// J_w the site's world-frame angular Jacobian (DynamicsData::ee_ang_jac), so
// R^T J_w its body-frame one, and J_r the right Jacobian of SO(3).
//
// At |r| = pi the two rotations are half a turn apart and two geodesics of
// equal length join them: r flips sign across that set (the cost w/2 |r|^2 is
// continuous there, its gradient is not), and r at exactly pi takes the sign
// of the quaternion's vector part as Eigen converts the matrix. J_r^{-1}
// stays finite up to pi (it is singular only at 2 pi).
#pragma once

#include <Eigen/Geometry>

#include "problems/costs/residual.h"

namespace mpc {

// log(R) for a rotation matrix R, the rotation vector with angle in [0, pi].
Eigen::Vector3d rotationLog(const Eigen::Matrix3d& rotation);
// J_r(r)^{-1} = I + [r]x / 2 + (1/t^2 - cot(t/2) / (2 t)) [r]x^2, t = |r|.
Eigen::Matrix3d rightJacobianInverse(const Eigen::Vector3d& r);

class EeOrientation : public Residual {
 public:
  explicit EeOrientation(int nv);
  std::unique_ptr<ResidualData> createData() const override;
  // The node's reference, a unit quaternion (world from site), in data this
  // residual created.
  static void setReference(ResidualData& d, const Eigen::Quaterniond& q);
  static const Eigen::Quaterniond& reference(const ResidualData& d);

  void calc(ResidualData& d, const NodePoint& p) const override;
  void jacobians(ResidualData& d, const NodePoint& p, Mat& rx, Mat& ru) const override;
  void addVjp(ResidualData& d, const NodePoint& p, double c, const Vec& g,
              CostDerivatives& out) const override;
  void addGaussNewton(ResidualData& d, const NodePoint& p, double c,
                      CostDerivatives& out) const override;

 private:
  int nv_;
};

}  // namespace mpc
