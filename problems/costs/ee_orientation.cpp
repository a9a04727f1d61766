#include "problems/costs/ee_orientation.h"

#include <cmath>

namespace mpc {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
struct EeOrientationData : ResidualData {
  explicit EeOrientationData(int nv)
      : ResidualData(3),
        reference(Eigen::Quaterniond::Identity()),
        reference_t(Matrix3d::Identity()),
        jr_inv(Matrix3d::Identity()),
        jac(Matrix3X::Zero(3, nv)) {}
  Eigen::Quaterniond reference;
  Matrix3d reference_t;  // R_k^T
  Matrix3d jr_inv;       // J_r^{-1}(r), from calc
  Matrix3X jac;          // dr/dq, for the Gauss-Newton Hessian
};

Matrix3d skew(const Vector3d& v) {
  Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// dr/dq = J_r^{-1} R^T J_w into d.jac.
void orientationJacobian(EeOrientationData& d, const NodePoint& p) {
  d.jac.noalias() = (d.jr_inv * p.dyn.ee_rot.transpose()) * p.dyn.ee_ang_jac;
}
}  // namespace

Vector3d rotationLog(const Matrix3d& rotation) {
  Eigen::Quaterniond q(rotation);
  // q and -q are the same rotation; w >= 0 picks the angle in [0, pi].
  const double sign = q.w() < 0 ? -1.0 : 1.0;
  const double w = sign * q.w();
  const Vector3d v = sign * q.vec();
  const double s = v.norm();  // sin(t/2)
  // t / s = 2 atan2(s, w) / s, which tends to 2 / w as s -> 0.
  return (s > 0 ? 2 * std::atan2(s, w) / s : 2 / w) * v;
}

Matrix3d rightJacobianInverse(const Vector3d& r) {
  const double t = r.norm();
  // The coefficient's series below t = 1e-2 (its terms cancel to 1/12 as t -> 0;
  // the next term, t^6 / 1209600, is below 1e-18 there).
  const double t2 = t * t;
  const double coefficient = t < 1e-2 ? 1.0 / 12 + t2 / 720 + t2 * t2 / 30240
                                      : 1 / t2 - std::cos(t / 2) / (2 * t * std::sin(t / 2));
  const Matrix3d k = skew(r);
  return Matrix3d::Identity() + 0.5 * k + coefficient * (k * k);
}

EeOrientation::EeOrientation(int nv) : Residual(3, kNeedsSiteRotation), nv_(nv) {}

std::unique_ptr<ResidualData> EeOrientation::createData() const {
  return std::make_unique<EeOrientationData>(nv_);
}

void EeOrientation::setReference(ResidualData& data, const Eigen::Quaterniond& q) {
  auto& d = static_cast<EeOrientationData&>(data);
  d.reference = q;
  d.reference_t = q.toRotationMatrix().transpose();
}

const Eigen::Quaterniond& EeOrientation::reference(const ResidualData& d) {
  return static_cast<const EeOrientationData&>(d).reference;
}

void EeOrientation::calc(ResidualData& data, const NodePoint& p) const {
  auto& d = static_cast<EeOrientationData&>(data);
  // Through a fixed-size map: GCC 12 misreads a Vector3d assigned to a
  // dynamic vector as an AVX read past its end (-Warray-bounds).
  Eigen::Map<Vector3d> r(d.r.data());
  r = rotationLog(d.reference_t * p.dyn.ee_rot);
  d.jr_inv = rightJacobianInverse(r);
}

void EeOrientation::jacobians(ResidualData& data, const NodePoint& p, Mat& rx, Mat& ru) const {
  auto& d = static_cast<EeOrientationData&>(data);
  orientationJacobian(d, p);
  rx.setZero();
  rx.leftCols(nv_) = d.jac;
  ru.setZero();
}

// c J_w^T R J_r^{-T} g: two 3x3 products and one 3 x nv, no Jacobian formed.
void EeOrientation::addVjp(ResidualData& data, const NodePoint& p, double c, const Vec& g,
                           CostDerivatives& out) const {
  auto& d = static_cast<EeOrientationData&>(data);
  const Vector3d world = p.dyn.ee_rot * (d.jr_inv.transpose() * Vector3d(g));
  out.lx.head(nv_).noalias() += c * p.dyn.ee_ang_jac.transpose() * world;
}

void EeOrientation::addGaussNewton(ResidualData& data, const NodePoint& p, double c,
                                   CostDerivatives& out) const {
  auto& d = static_cast<EeOrientationData&>(data);
  orientationJacobian(d, p);
  out.lxx.topLeftCorner(nv_, nv_).noalias() += c * d.jac.transpose() * d.jac;
}

}  // namespace mpc
