#include <gtest/gtest.h>

#include <cmath>

#include "harness/config.h"
#include "harness/scenario.h"
#include "harness/tasks/circle.h"
#include "support.h"

namespace mpc {
namespace {

// The circle of the default task at time t (from its 2 s start).
Eigen::Vector3d circle(double t) { return test::circleTarget(t); }

const Eigen::Vector3d kStart(0.6, 0, 0.155);

// The paper's task: the circle from kStart at 2 rad/s from 2 s on.
TaskConfig paperTask() {
  TaskConfig task;
  task.motion = std::make_shared<CircleTask>(kStart, 0.15, 2.0, Eigen::Vector3d::UnitX());
  return task;
}

TEST(Scenario, TargetIsTheStartPointBeforeTheStartThenOnTheCircle) {
  const TaskConfig task = paperTask();
  EXPECT_FALSE(trackingPhase(task, 1.999));
  EXPECT_EQ(targetAt(task, 1.999), kStart);
  EXPECT_TRUE(trackingPhase(task, 2000 * 0.001));
  const Eigen::Vector3d quarter = targetAt(task, task.start_s + M_PI / 2 / 2.0);
  EXPECT_LT((quarter - (kStart + Eigen::Vector3d(0, 0.15, 0.15))).norm(), 1e-12);
}

// The OCP with weights that tell every phase and node kind apart.
Ocp distinctWeightsOcp() {
  OcpSettings settings;
  settings.weights.ee_tracking = 30;
  settings.weights.ee_tracking_terminal = 31;
  settings.weights.ee_reaching = 1;
  settings.weights.ee_reaching_terminal = 0.4;
  return Ocp(makeDynamicsProvider("analytic", test::arm()), settings);
}

TEST(Scenario, LastCycleBeforeTheStartReachesTheStartPointWithReachingWeights) {
  Ocp ocp = distinctWeightsOcp();
  const TaskConfig task = paperTask();
  // Nodes 1..5 of this cycle lie after the start: the phase is the cycle's.
  setNodeTargets(ocp, task, 1.999);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(ocp.target(k), kStart) << "node " << k;
    EXPECT_EQ(ocp.trackingWeight(k), 1.0) << "node " << k;
  }
  EXPECT_EQ(ocp.target(5), kStart);
  EXPECT_EQ(ocp.trackingWeight(5), 0.4);
}

TEST(Scenario, FirstCycleAfterTheStartTracksTheCircleNodeByNode) {
  Ocp ocp = distinctWeightsOcp();
  const TaskConfig task = paperTask();
  const double t = 2000 * 0.001;  // the closed loop's cycle 2000
  setNodeTargets(ocp, task, t);
  for (int k = 0; k < 5; ++k) {
    EXPECT_LT((ocp.target(k) - circle(2.0 + k * 0.04)).norm(), 1e-12) << "node " << k;
    EXPECT_EQ(ocp.trackingWeight(k), 30.0) << "node " << k;
  }
  // The terminal node shares running node N-1's target, with its own weight.
  EXPECT_LT((ocp.target(5) - circle(2.0 + 4 * 0.04)).norm(), 1e-12);
  EXPECT_GT((ocp.target(5) - circle(2.0 + 5 * 0.04)).norm(), 1e-3);
  EXPECT_EQ(ocp.trackingWeight(5), 31.0);
}

TEST(Scenario, PerNodeScheduleGivesEachNodeThePhaseOfItsOwnTime) {
  Ocp ocp = distinctWeightsOcp();
  TaskConfig task = paperTask();
  task.schedule = Schedule::PerNode;
  // Nodes 0..2 lie before the start (1.9, 1.94, 1.98 s), nodes 3..5 after it.
  setNodeTargets(ocp, task, 1.9);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(ocp.target(k), kStart) << "node " << k;
    EXPECT_EQ(ocp.trackingWeight(k), 1.0) << "node " << k;
  }
  for (int k = 3; k <= 5; ++k)
    EXPECT_LT((ocp.target(k) - circle(1.9 + k * 0.04)).norm(), 1e-12) << "node " << k;
  EXPECT_EQ(ocp.trackingWeight(4), 30.0);
  EXPECT_EQ(ocp.trackingWeight(5), 31.0);  // the terminal node at t + N dt, its own weight
}

// A trajectory file with quaternions gives every node its orientation
// reference on the positions' clock: the start's before the task starts, the
// node's time after it, the terminal node at running node N-1's.
TEST(Scenario, TrajectoryOrientationsBecomeTheNodesOrientationReferences) {
  const Config c = loadConfig(std::string(MPC_SOURCE_DIR) + "/configs/panda.json",
                              {"task.type=trajectory", "task.file=trajectories/panda_eight.csv",
                               "ocp.weights.ee_orientation=1"});
  ASSERT_TRUE(c.task.motion->hasOrientation());
  Ocp ocp(c.dynamics, c.ocp);
  const int N = ocp.horizon();
  auto expectReference = [&](int k, const Eigen::Quaterniond& q) {
    EXPECT_LT(ocp.orientationTarget(k).angularDistance(q), 1e-12) << "node " << k;
  };
  setNodeTargets(ocp, c.task, 1.5);
  for (int k = 0; k <= N; ++k) expectReference(k, c.task.motion->orientation(0));
  const double t = 3.2;
  setNodeTargets(ocp, c.task, t);
  for (int k = 0; k <= N; ++k)
    expectReference(k, c.task.motion->orientation(t + std::min(k, N - 1) * ocp.dt() -
                                                  c.task.start_s));
  EXPECT_GT(ocp.orientationTarget(0).angularDistance(ocp.orientationTarget(N - 1)), 1e-3);
}

TEST(Scenario, RunningTrackingWeightFollowsTheCyclesPhase) {
  CostWeights w;
  w.ee_tracking = 30;
  w.ee_reaching = 1;
  const TaskConfig task = paperTask();
  EXPECT_EQ(runningTrackingWeight(w, task, 1.999), 1.0);
  EXPECT_EQ(runningTrackingWeight(w, task, 2.0), 30.0);
}

}  // namespace
}  // namespace mpc
