#include "problems/constraints/state_bounds.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "problems/keys.h"

namespace mpc {

Vec kukaIiwa14VelocityLimits() {
  Vec deg(7);
  deg << 85, 85, 100, 75, 130, 135, 135;
  return deg * (M_PI / 180);
}

namespace {
const char* familyName(StateBounds::Block b) {
  return b == StateBounds::Block::Positions ? "constraints.joint_position"
                                            : "constraints.joint_velocity";
}

nlohmann::json toJson(const Vec& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
}  // namespace

StateBounds::StateBounds(Block block, Vec lower, Vec upper)
    : Residual(2 * static_cast<int>(lower.size()), 0),
      block_(block),
      offset_(block == Block::Positions ? 0 : static_cast<int>(lower.size())),
      lower_(std::move(lower)),
      upper_(std::move(upper)) {
  const std::string key = familyName(block);
  if (upper_.size() != lower_.size())
    throw std::invalid_argument(key + ": needs as many lower as upper bounds");
  if (!lower_.allFinite() || !upper_.allFinite())
    throw std::invalid_argument(key + ": bounds must be finite");
  for (int i = 0; i < lower_.size(); ++i)
    if (!(lower_[i] <= upper_[i]))
      throw std::invalid_argument(key + ": joint " + std::to_string(i) + " has lower > upper");
}

std::shared_ptr<const StateBounds> StateBounds::jointPositions(Vec lower, Vec upper) {
  return std::make_shared<StateBounds>(Block::Positions, std::move(lower), std::move(upper));
}

std::shared_ptr<const StateBounds> StateBounds::jointVelocities(const Vec& limit) {
  for (int i = 0; i < limit.size(); ++i)
    if (!(std::isfinite(limit[i]) && limit[i] > 0))
      throw std::invalid_argument("constraints.joint_velocity: limits must be finite and > 0");
  return std::make_shared<StateBounds>(Block::Velocities, -limit, limit);
}

// As the config reads back: the margin is in the bounds.
nlohmann::json StateBounds::keys() const {
  if (block_ == Block::Positions)
    return {{"lower_rad", toJson(lower_)},
            {"upper_rad", toJson(upper_)},
            {"margin_rad", 0.0}};
  return {{"limit_rad_s", toJson(upper_)}};
}

void StateBounds::calc(ResidualData& d, const NodePoint& p) const {
  const int n = static_cast<int>(lower_.size());
  d.r.head(n) = p.x.segment(offset_, n) - upper_;
  d.r.tail(n) = lower_ - p.x.segment(offset_, n);
}

void StateBounds::jacobians(ResidualData&, const NodePoint&, Mat& rx, Mat& ru) const {
  const int n = static_cast<int>(lower_.size());
  rx.setZero();
  rx.block(0, offset_, n, n).diagonal().setOnes();
  rx.block(n, offset_, n, n).diagonal().setConstant(-1);
  ru.setZero();
}

void StateBounds::addVjp(ResidualData&, const NodePoint&, double c, const VecRef& g,
                         CostDerivatives& out) const {
  const int n = static_cast<int>(lower_.size());
  out.lx.segment(offset_, n) += c * (g.head(n) - g.tail(n));
}

// Each entry of the block is in two rows, with +1 and -1.
void StateBounds::addGaussNewton(ResidualData&, const NodePoint&, double c,
                                 CostDerivatives& out) const {
  out.lxx.diagonal().segment(offset_, lower_.size()).array() += 2 * c;
}

std::shared_ptr<const Residual> parseJointPosition(Params& o, const ArmModel& arm, bool enabled) {
  const double inf = std::numeric_limits<double>::infinity();
  const double margin = o.number("margin_rad", 0, 0, 10);
  const mjModel* m = arm.mj();
  const int nv = arm.nv();
  Vec lower(nv), upper(nv);
  for (int j = 0; j < m->njnt; ++j) {
    lower[m->jnt_dofadr[j]] = m->jnt_limited[j] ? m->jnt_range[2 * j] : -inf;
    upper[m->jnt_dofadr[j]] = m->jnt_limited[j] ? m->jnt_range[2 * j + 1] : inf;
  }
  lower = keys::vector(o, "lower_rad", lower, nv);
  upper = keys::vector(o, "upper_rad", upper, nv);
  o.finish();
  if (!enabled) return nullptr;
  for (int i = 0; i < nv; ++i) {
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]))
      keys::fail(o.keyPath("lower_rad"), "joint " + std::to_string(i) +
                                             " has no finite range in " + arm.path() +
                                             ": give lower_rad and upper_rad");
    if (!(lower[i] + margin <= upper[i] - margin))
      keys::fail(o.keyPath("margin_rad"),
                 "joint " + std::to_string(i) + "'s range [" + keys::show(lower[i]) + ", " +
                     keys::show(upper[i]) + "] is empty after the margin " + keys::show(margin));
  }
  return StateBounds::jointPositions(lower.array() + margin, upper.array() - margin);
}

namespace {
// KUKA's published limits fit the LBR iiwa 14 models only (both are named iiwa14*).
bool isIiwa14(const ArmModel& arm) { return std::string(arm.mj()->names).rfind("iiwa14", 0) == 0; }
}  // namespace

std::shared_ptr<const Residual> parseJointVelocity(Params& o, const ArmModel& arm, bool enabled) {
  const int nv = arm.nv();
  const bool given = o.has("limit_rad_s");
  const Vec limit =
      keys::vector(o, "limit_rad_s", isIiwa14(arm) ? kukaIiwa14VelocityLimits() : Vec(), nv);
  o.finish();
  if (!enabled) return nullptr;
  if (!given && !isIiwa14(arm))
    keys::fail(o.keyPath("limit_rad_s"), "has no default for " + arm.path() +
                                             " (KUKA's are the LBR iiwa 14's): give nv limits");
  for (int i = 0; i < nv; ++i)
    if (!(limit[i] > 0 && std::isfinite(limit[i])))
      keys::fail(o.keyPath("limit_rad_s") + "[" + std::to_string(i) + "]",
                 "must be finite and > 0 (got " + keys::show(limit[i]) + ")");
  return StateBounds::jointVelocities(limit);
}

}  // namespace mpc
