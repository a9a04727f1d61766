// Box bounds on one block of the state, lower <= x_b <= upper with x_b =
// x.segment(offset, n), as the residual g = (x_b - upper, lower - x_b) <= 0.
// Two families (configs/README.md):
//   joint_position: the q block, the model's joint ranges shrunk by a margin
//     or per-joint ranges from the config;
//   joint_velocity: the v block, |v_i| <= limit_i, KUKA's published LBR
//     iiwa 14 R820 limits by default or limits from the config.
#pragma once

#include <memory>

#include "problems/residual.h"
#include "problems/model.h"
#include "problems/params.h"

namespace mpc {

// KUKA's data sheet for the LBR iiwa 14 R820: 85, 85, 100, 75, 130, 135,
// 135 deg/s (/work/shared/reference/iiwa14.md), in rad/s.
Vec kukaIiwa14VelocityLimits();

class StateBounds : public Residual {
 public:
  enum class Block { Positions, Velocities };
  // lower and upper have nv entries each, finite, lower <= upper (and
  // symmetric for velocities); throws std::invalid_argument naming
  // constraints.<family> otherwise.
  StateBounds(Block block, Vec lower, Vec upper);
  // The joint_position family: lower <= q <= upper.
  static std::shared_ptr<const StateBounds> jointPositions(Vec lower, Vec upper);
  // The joint_velocity family: -limit <= v <= limit, each limit > 0.
  static std::shared_ptr<const StateBounds> jointVelocities(const Vec& limit);

  // The joints it bounds.
  int nv() const { return static_cast<int>(lower_.size()); }
  nlohmann::json keys() const override;
  void calc(ResidualData& d, const NodePoint& p) const override;
  void jacobians(ResidualData& d, const NodePoint& p, Mat& rx, Mat& ru) const override;
  void addVjp(ResidualData& d, const NodePoint& p, double c, const VecRef& g,
              CostDerivatives& out) const override;
  void addGaussNewton(ResidualData& d, const NodePoint& p, double c,
                      CostDerivatives& out) const override;

 private:
  Block block_;
  int offset_;
  Vec lower_, upper_;
};

// The joint_position family's keys {margin_rad, lower_rad, upper_rad} and the
// joint_velocity family's {limit_rad_s} from its entry, against the model;
// null when the family is off (its keys are then read but not checked
// against the model).
std::shared_ptr<const Residual> parseJointPosition(Params& entry, const ArmModel& arm,
                                                   bool enabled);
std::shared_ptr<const Residual> parseJointVelocity(Params& entry, const ArmModel& arm,
                                                   bool enabled);

}  // namespace mpc
