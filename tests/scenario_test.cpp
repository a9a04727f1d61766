#include <gtest/gtest.h>

#include <cmath>

#include "harness/scenario.h"

namespace mpc {
namespace {

TEST(Scenario, TargetIsInactiveBeforeTheStartThenOnTheCircle) {
  const TaskConfig task;
  EXPECT_FALSE(targetAt(task, 1.999).active);
  EXPECT_EQ(targetAt(task, 1.999).p, task.center_m);
  const Target quarter = targetAt(task, task.start_s + M_PI / 2 / task.omega_rad_s);
  EXPECT_TRUE(quarter.active);
  EXPECT_LT((quarter.p - (task.center_m + Eigen::Vector3d(0, 0.15, 0.15))).norm(), 1e-12);
}

}  // namespace
}  // namespace mpc
