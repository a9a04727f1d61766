#include "problems/constraints/state_bounds.h"

#include <cmath>
#include <memory>

namespace mpc {

Vec kukaIiwa14VelocityLimits() {
  Vec deg(7);
  deg << 85, 85, 100, 75, 130, 135, 135;
  return deg * (M_PI / 180);
}

StateBounds::StateBounds(const char* name, int offset, Vec lower, Vec upper)
    : name_(name), offset_(offset), lower_(std::move(lower)), upper_(std::move(upper)) {}

std::unique_ptr<StateBounds> StateBounds::jointPositions(Vec lower, Vec upper) {
  return std::make_unique<StateBounds>("joint_position", 0, std::move(lower), std::move(upper));
}

std::unique_ptr<StateBounds> StateBounds::jointVelocities(const Vec& limit) {
  return std::make_unique<StateBounds>("joint_velocity", static_cast<int>(limit.size()), -limit,
                                       limit);
}

void StateBounds::calc(const DynamicsData&, const VecRef& x, VecOut g) const {
  const int n = static_cast<int>(lower_.size());
  g.head(n) = x.segment(offset_, n) - upper_;
  g.tail(n) = lower_ - x.segment(offset_, n);
}

void StateBounds::addJacobianTransposeTimes(const DynamicsData&, const VecRef&, const VecRef& w,
                                            VecOut lx) const {
  const int n = static_cast<int>(lower_.size());
  lx.segment(offset_, n) += w.head(n) - w.tail(n);
}

void StateBounds::jacobian(const DynamicsData&, const VecRef&, MatOut gx) const {
  const int n = static_cast<int>(lower_.size());
  gx.setZero();
  gx.block(0, offset_, n, n).diagonal().setOnes();
  gx.block(n, offset_, n, n).diagonal().setConstant(-1);
}

}  // namespace mpc
