// Box bounds on one block of the state, lower <= x_b <= upper with x_b =
// x.segment(offset, n), as g = (x_b - upper, lower - x_b) <= 0. Two families
// (configs/README.md):
//   joint_position: the q block, the model's joint ranges shrunk by a margin
//     or per-joint ranges from the config;
//   joint_velocity: the v block, |v_i| <= limit_i, KUKA's published LBR
//     iiwa 14 R820 limits by default or limits from the config.
#pragma once

#include <memory>

#include "problems/constraints/constraint.h"

namespace mpc {

// KUKA's data sheet for the LBR iiwa 14 R820: 85, 85, 100, 75, 130, 135,
// 135 deg/s (/work/shared/reference/iiwa14.md), in rad/s.
Vec kukaIiwa14VelocityLimits();

class StateBounds : public ConstraintResidual {
 public:
  // lower and upper have n entries each, lower <= upper (checked by the caller).
  StateBounds(const char* name, int offset, Vec lower, Vec upper);
  // The joint_position family: lower <= q <= upper.
  static std::unique_ptr<StateBounds> jointPositions(Vec lower, Vec upper);
  // The joint_velocity family: -limit <= v <= limit.
  static std::unique_ptr<StateBounds> jointVelocities(const Vec& limit);

  const char* name() const override { return name_; }
  int dim() const override { return 2 * static_cast<int>(lower_.size()); }
  void calc(const DynamicsData& d, const VecRef& x, VecOut g) const override;
  void addJacobianTransposeTimes(const DynamicsData& d, const VecRef& x, const VecRef& w,
                                 VecOut lx) const override;
  void jacobian(const DynamicsData& d, const VecRef& x, MatOut gx) const override;

 private:
  const char* name_;
  int offset_;
  Vec lower_, upper_;
};

}  // namespace mpc
