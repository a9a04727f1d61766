#include "problems/constraints/ee_half_spaces.h"

#include <cmath>
#include <stdexcept>

#include "problems/keys.h"

namespace mpc {

EeHalfSpaces::EeHalfSpaces(std::vector<HalfSpace> planes, const std::string& key)
    : Residual(static_cast<int>(planes.size()), kNeedsSitePosition), planes_(std::move(planes)) {
  for (size_t j = 0; j < planes_.size(); ++j) {
    HalfSpace& h = planes_[j];
    const std::string at = key + "[" + std::to_string(j) + "]";
    if (!(std::abs(h.normal.norm() - 1) <= 1e-6))
      keys::fail(at + ".normal", "must be a unit vector (its norm is " +
                                     keys::show(h.normal.norm()) + ")");
    if (!std::isfinite(h.offset_m)) keys::fail(at + ".offset_m", "must be finite");
    h.normal.normalize();
  }
}

nlohmann::json EeHalfSpaces::keys() const {
  nlohmann::json planes = nlohmann::json::array();
  for (const HalfSpace& h : planes_)
    planes.push_back({{"normal", {h.normal.x(), h.normal.y(), h.normal.z()}},
                      {"offset_m", h.offset_m}});
  return {{"planes", planes}};
}

void EeHalfSpaces::calc(ResidualData& d, const NodePoint& p) const {
  for (size_t j = 0; j < planes_.size(); ++j)
    d.r[j] = planes_[j].normal.dot(p.dyn.ee_pos) - planes_[j].offset_m;
}

void EeHalfSpaces::jacobians(ResidualData&, const NodePoint& p, Mat& rx, Mat& ru) const {
  const int nv = static_cast<int>(p.dyn.ee_jac.cols());
  rx.setZero();
  for (size_t j = 0; j < planes_.size(); ++j)
    rx.row(j).head(nv).noalias() = planes_[j].normal.transpose() * p.dyn.ee_jac;
  ru.setZero();
}

// lx_q += c ee_jac^T (sum_j g_j n_j): one 3-vector, one product.
void EeHalfSpaces::addVjp(ResidualData&, const NodePoint& p, double c, const VecRef& g,
                          CostDerivatives& out) const {
  Eigen::Vector3d pull = Eigen::Vector3d::Zero();
  for (size_t j = 0; j < planes_.size(); ++j) pull += g[j] * planes_[j].normal;
  out.lx.head(p.dyn.ee_jac.cols()).noalias() += c * p.dyn.ee_jac.transpose() * pull;
}

// c J^T (sum_j n_j n_j^T) J.
void EeHalfSpaces::addGaussNewton(ResidualData&, const NodePoint& p, double c,
                                  CostDerivatives& out) const {
  Eigen::Matrix3d normals = Eigen::Matrix3d::Zero();
  for (const HalfSpace& h : planes_) normals += h.normal * h.normal.transpose();
  const Matrix3X& jac = p.dyn.ee_jac;
  out.lxx.topLeftCorner(jac.cols(), jac.cols()).noalias() += c * jac.transpose() * normals * jac;
}

std::shared_ptr<const Residual> parseHalfSpaces(const nlohmann::json& list,
                                                const std::string& key) {
  if (!list.is_array() || list.empty())
    keys::fail(key, "must be a non-empty array of {normal, offset_m} (got " + list.dump() + ")");
  std::vector<HalfSpace> planes;
  for (size_t j = 0; j < list.size(); ++j) {
    Params h(list[j], key + "[" + std::to_string(j) + "]");
    if (!h.has("normal")) keys::fail(h.keyPath("normal"), "is required (a unit 3-vector)");
    if (!h.has("offset_m")) keys::fail(h.keyPath("offset_m"), "is required (metres)");
    HalfSpace plane;
    plane.normal = keys::vector(h, "normal", Vec(), 3);
    plane.offset_m = h.number("offset_m", 0, -100, 100);
    h.finish();
    planes.push_back(plane);
  }
  return std::make_shared<EeHalfSpaces>(std::move(planes), key);
}

std::shared_ptr<const Residual> parseHalfSpaces(Params& entry, const ArmModel&, bool enabled) {
  const std::string key = entry.keyPath("planes");
  const nlohmann::json& list = entry.raw("planes");
  entry.finish();
  if (!enabled) return nullptr;
  if (list.is_null()) keys::fail(key, "is required (an array of {normal, offset_m})");
  return parseHalfSpaces(list, key);
}

}  // namespace mpc
