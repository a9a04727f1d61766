// The end-effector orientation residual r = log(R_k^T R(q)) in so(3), R(q)
// the site's rotation (world from site) and R_k the node's reference, with
// the rotation vector's angle |r| in [0, pi]. Its Jacobian is
//   dr/dq = J_r^{-1}(r) R^T J_w,
// J_w the site's world-frame angular Jacobian (its Frame's ang_jac), so
// R^T J_w its body-frame one, and J_r the right Jacobian of SO(3).
//
// At |r| = pi the two rotations are half a turn apart and two geodesics of
// equal length join them: r flips sign across that set (the cost w/2 |r|^2 is
// continuous there, its gradient is not), and r at exactly pi takes the sign
// of the quaternion's vector part as Eigen converts the matrix. J_r^{-1}
// stays finite up to pi (it is singular only at 2 pi).
#pragma once

#include <Eigen/Geometry>

#include <optional>

#include "problems/keys.h"
#include "problems/params.h"
#include "problems/residual.h"

namespace mpc {

// log(R) for a rotation matrix R, the rotation vector with angle in [0, pi].
Eigen::Vector3d rotationLog(const Eigen::Matrix3d& rotation);
// J_r(r)^{-1} = I + [r]x / 2 + (1/t^2 - cot(t/2) / (2 t)) [r]x^2, t = |r|.
Eigen::Matrix3d rightJacobianInverse(const Eigen::Vector3d& r);

class EeOrientation : public Residual {
 public:
  struct Params : ResidualParams {
    // The node's reference R_k (world from site): any finite nonzero
    // quaternion, normalised here; throws std::invalid_argument otherwise.
    void setReference(const Eigen::Quaterniond& q);
    const Eigen::Quaterniond& reference() const { return reference_; }

   private:
    friend class EeOrientation;
    Eigen::Quaterniond reference_ = Eigen::Quaterniond::Identity();
    Eigen::Matrix3d reference_t_ = Eigen::Matrix3d::Identity();  // R_k^T
  };
  struct Data : ResidualData {
    explicit Data(int nv);
    Eigen::Matrix3d jr_inv;  // J_r^{-1}(r), from calc
    Matrix3X jac;            // dr/dq, for the Gauss-Newton Hessian
  };

  // R(q) is site's; every node starts at reference (normalised; unset: the
  // site's orientation at context.x_ref's configuration). Throws
  // std::invalid_argument on a zero or non-finite reference.
  EeOrientation(const TermContext& context, keys::Site site,
                std::optional<Eigen::Quaterniond> reference);
  std::unique_ptr<ResidualParams> createParams() const override;
  std::unique_ptr<ResidualData> createData() const override;
  nlohmann::json keys() const override;

  void calc(ResidualData& d, const NodePoint& p) const override;
  void jacobians(ResidualData& d, const NodePoint& p, Mat& rx, Mat& ru) const override;
  void addVjp(ResidualData& d, const NodePoint& p, double c, const VecRef& g,
              CostDerivatives& out) const override;
  void addGaussNewton(ResidualData& d, const NodePoint& p, double c,
                      CostDerivatives& out) const override;

 private:
  // dr/dq = J_r^{-1} R^T J_w into d.jac, after calc.
  static void orientationJacobian(Data& d, const NodePoint& p);

  int nv_;
  std::string site_;                         // as the entry gave it
  std::optional<Eigen::Quaterniond> given_;  // as the entry gave it (the metrics echo it)
  Eigen::Quaterniond start_;                 // every node's reference to begin with
};

// An ocp.costs entry's keys: site (default the config's ee_site) and
// reference, [w, x, y, z] of norm 1 within 1e-6 (default: the site's
// orientation at x_ref).
std::shared_ptr<const Residual> makeEeOrientation(Params& keys, const TermContext& context);

}  // namespace mpc
