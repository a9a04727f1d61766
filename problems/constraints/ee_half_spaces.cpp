#include "problems/constraints/ee_half_spaces.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "problems/keys.h"

namespace mpc {

namespace {
// The planes' sites, each once, in the order they first appear.
std::vector<SiteRequest> sitesOf(const std::vector<HalfSpace>& planes) {
  std::vector<SiteRequest> sites;
  for (const HalfSpace& h : planes)
    if (std::none_of(sites.begin(), sites.end(),
                     [&](const SiteRequest& s) { return s.site == h.site.id; }))
      sites.push_back({h.site.id, false});
  return sites;
}
}  // namespace

EeHalfSpaces::EeHalfSpaces(std::vector<HalfSpace> planes, const std::string& key)
    : Residual(static_cast<int>(planes.size()), 0, sitesOf(planes)), planes_(std::move(planes)) {
  for (size_t j = 0; j < planes_.size(); ++j) {
    HalfSpace& h = planes_[j];
    const std::string at = key + "[" + std::to_string(j) + "]";
    if (!(std::abs(h.normal.norm() - 1) <= 1e-6))
      keys::fail(at + ".normal", "must be a unit vector (its norm is " +
                                     keys::show(h.normal.norm()) + ")");
    if (!std::isfinite(h.offset_m)) keys::fail(at + ".offset_m", "must be finite");
    h.normal.normalize();
    size_t s = 0;
    while (sites()[s].site != h.site.id) ++s;
    site_of_.push_back(s);
  }
}

nlohmann::json EeHalfSpaces::keys() const {
  nlohmann::json planes = nlohmann::json::array();
  for (const HalfSpace& h : planes_) {
    nlohmann::json& plane = planes.emplace_back(nlohmann::json{
        {"normal", {h.normal.x(), h.normal.y(), h.normal.z()}}, {"offset_m", h.offset_m}});
    // Left out when not given: it follows ee_site then.
    if (!h.site.given.empty()) plane["site"] = h.site.given;
  }
  return {{"planes", planes}};
}

void EeHalfSpaces::calc(ResidualData& d, const NodePoint& p) const {
  for (size_t j = 0; j < planes_.size(); ++j)
    d.r[j] = planes_[j].normal.dot(p.dyn.frame(d.frames[site_of_[j]]).pos) - planes_[j].offset_m;
}

void EeHalfSpaces::jacobians(ResidualData& d, const NodePoint& p, Mat& rx, Mat& ru) const {
  rx.setZero();
  for (size_t j = 0; j < planes_.size(); ++j) {
    const Matrix3X& jac = p.dyn.frame(d.frames[site_of_[j]]).jac;
    rx.row(j).head(jac.cols()).noalias() = planes_[j].normal.transpose() * jac;
  }
  ru.setZero();
}

// Per site s, lx_q += c J_s^T (sum_{j on s} g_j n_j): one 3-vector, one product.
void EeHalfSpaces::addVjp(ResidualData& d, const NodePoint& p, double c, const VecRef& g,
                          CostDerivatives& out) const {
  for (size_t s = 0; s < sites().size(); ++s) {
    Eigen::Vector3d pull = Eigen::Vector3d::Zero();
    for (size_t j = 0; j < planes_.size(); ++j)
      if (site_of_[j] == s) pull += g[j] * planes_[j].normal;
    const Matrix3X& jac = p.dyn.frame(d.frames[s]).jac;
    out.lx.head(jac.cols()).noalias() += c * jac.transpose() * pull;
  }
}

// c sum_s J_s^T (sum_{j on s} n_j n_j^T) J_s: a row of g reads one site only.
void EeHalfSpaces::addGaussNewton(ResidualData& d, const NodePoint& p, double c,
                                  CostDerivatives& out) const {
  for (size_t s = 0; s < sites().size(); ++s) {
    Eigen::Matrix3d normals = Eigen::Matrix3d::Zero();
    for (size_t j = 0; j < planes_.size(); ++j)
      if (site_of_[j] == s) normals += planes_[j].normal * planes_[j].normal.transpose();
    const Matrix3X& jac = p.dyn.frame(d.frames[s]).jac;
    out.lxx.topLeftCorner(jac.cols(), jac.cols()).noalias() +=
        c * jac.transpose() * normals * jac;
  }
}

std::shared_ptr<const Residual> parseHalfSpaces(const nlohmann::json& list,
                                                const std::string& key, const ArmModel& arm) {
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
    plane.site = keys::site(h, "site", arm);
    h.finish();
    planes.push_back(plane);
  }
  return std::make_shared<EeHalfSpaces>(std::move(planes), key);
}

std::shared_ptr<const Residual> parseHalfSpaces(Params& entry, const ArmModel& arm, bool enabled) {
  const std::string key = entry.keyPath("planes");
  const nlohmann::json& list = entry.raw("planes");
  entry.finish();
  if (!enabled) return nullptr;
  if (list.is_null()) keys::fail(key, "is required (an array of {normal, offset_m})");
  return parseHalfSpaces(list, key, arm);
}

}  // namespace mpc
