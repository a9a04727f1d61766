#include "problems/costs/ee_orientation.h"

#include <cmath>
#include <stdexcept>

#include "problems/keys.h"

namespace mpc {

using Eigen::Matrix3d;
using Eigen::Vector3d;

EeOrientation::Data::Data(int nv)
    : ResidualData(3), jr_inv(Matrix3d::Identity()), jac(Matrix3X::Zero(3, nv)) {}

void EeOrientation::Params::setReference(const Eigen::Quaterniond& q) {
  const double norm = q.norm();
  // A C string: a std::string per call would allocate on every control cycle.
  if (!(std::isfinite(norm) && norm > 0))
    throw std::invalid_argument("orientation reference must be a nonzero quaternion");
  reference_ = q.normalized();
  reference_t_ = reference_.toRotationMatrix().transpose();
}

using Data = EeOrientation::Data;

namespace {
Matrix3d skew(const Vector3d& v) {
  Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}
}  // namespace

void EeOrientation::orientationJacobian(Data& d, const NodePoint& p) {
  const Frame& f = p.dyn.frame(d.frames[0]);
  d.jac.noalias() = (d.jr_inv * f.rot.transpose()) * f.ang_jac;
}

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

EeOrientation::EeOrientation(const TermContext& context, keys::Site site,
                             std::optional<Eigen::Quaterniond> reference)
    : Residual(3, 0, {{site.id, true}}),
      nv_(context.dynamics.nv()),
      site_(std::move(site.given)),
      given_(reference) {
  if (reference) {
    const double norm = reference->norm();
    if (!(std::isfinite(norm) && norm > 0))
      throw std::invalid_argument("ee_orientation: the reference must be a nonzero quaternion");
    start_ = reference->normalized();
  } else {
    const auto d = context.dynamics.createData();
    const int frame = d->addFrame(site.id, true);
    context.dynamics.kinematics(*d, context.x_ref.head(nv_), false);
    start_ = Eigen::Quaterniond(d->frame(frame).rot);
  }
}

std::unique_ptr<ResidualParams> EeOrientation::createParams() const {
  auto p = std::make_unique<Params>();
  // As given: a derived reference is a rotation matrix's quaternion, which
  // normalising again would move in its last bits.
  p->reference_ = start_;
  p->reference_t_ = start_.toRotationMatrix().transpose();
  return p;
}

std::unique_ptr<ResidualData> EeOrientation::createData() const {
  return std::make_unique<Data>(nv_);
}

nlohmann::json EeOrientation::keys() const {
  nlohmann::json j = nlohmann::json::object();
  // Left out when not given: it follows ee_site then.
  if (!site_.empty()) j["site"] = site_;
  // Left out when derived: a config may not spell a default as null.
  if (given_) j["reference"] = {given_->w(), given_->x(), given_->y(), given_->z()};
  return j;
}

std::shared_ptr<const Residual> makeEeOrientation(Params& keys, const TermContext& context) {
  keys::Site site = keys::site(keys, "site", context.dynamics.model());
  return std::make_shared<EeOrientation>(context, std::move(site),
                                         keys::unitQuaternion(keys, "reference"));
}

void EeOrientation::calc(ResidualData& data, const NodePoint& p) const {
  auto& d = static_cast<Data&>(data);
  // Through a fixed-size map: GCC 12 misreads a Vector3d assigned to a
  // dynamic vector as an AVX read past its end (-Warray-bounds).
  Eigen::Map<Vector3d> r(d.r.data());
  const Matrix3d& reference_t = static_cast<const Params&>(*d.params).reference_t_;
  r = rotationLog(reference_t * p.dyn.frame(d.frames[0]).rot);
  d.jr_inv = rightJacobianInverse(r);
}

void EeOrientation::jacobians(ResidualData& data, const NodePoint& p, Mat& rx, Mat& ru) const {
  auto& d = static_cast<Data&>(data);
  orientationJacobian(d, p);
  rx.setZero();
  rx.leftCols(nv_) = d.jac;
  ru.setZero();
}

// c J_w^T R J_r^{-T} g: two 3x3 products and one 3 x nv, no Jacobian formed.
void EeOrientation::addVjp(ResidualData& data, const NodePoint& p, double c, const VecRef& g,
                           CostDerivatives& out) const {
  auto& d = static_cast<Data&>(data);
  const Frame& f = p.dyn.frame(d.frames[0]);
  const Vector3d world = f.rot * (d.jr_inv.transpose() * Vector3d(g));
  out.lx.head(nv_).noalias() += c * f.ang_jac.transpose() * world;
}

void EeOrientation::addGaussNewton(ResidualData& data, const NodePoint& p, double c,
                                   CostDerivatives& out) const {
  auto& d = static_cast<Data&>(data);
  orientationJacobian(d, p);
  out.lxx.topLeftCorner(nv_, nv_).noalias() += c * d.jac.transpose() * d.jac;
}

}  // namespace mpc
