#include <gtest/gtest.h>

#include <cmath>

#include "harness/app/config.h"
#include "harness/loop/assembly.h"
#include "harness/loop/scenario.h"
#include "harness/loop/tasks/circle.h"
#include "problems/costs/ee_orientation.h"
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
  CostWeights w;
  w.ee_tracking = 30;
  w.ee_tracking_terminal = 31;
  w.ee_reaching = 1;
  w.ee_reaching_terminal = 0.4;
  std::shared_ptr<const DynamicsProvider> dynamics = makeDynamicsProvider("analytic", test::arm());
  return Ocp(dynamics, test::paperSettings(*dynamics, w));
}

const Eigen::Vector3d& target(const Ocp& ocp, int k) { return test::target(ocp, k); }
double trackingWeight(const Ocp& ocp, int k) { return ocp.weight(*ocp.term<EePosition>(), k); }

TEST(Scenario, LastCycleBeforeTheStartReachesTheStartPointWithReachingWeights) {
  Ocp ocp = distinctWeightsOcp();
  const TaskConfig task = paperTask();
  // Nodes 1..5 of this cycle lie after the start: the phase is the cycle's.
  setNodeTargets(ocp, task, 1.999);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(target(ocp, k), kStart) << "node " << k;
    EXPECT_EQ(trackingWeight(ocp, k), 1.0) << "node " << k;
  }
  EXPECT_EQ(target(ocp, 5), kStart);
  EXPECT_EQ(trackingWeight(ocp, 5), 0.4);
}

TEST(Scenario, FirstCycleAfterTheStartTracksTheCircleNodeByNode) {
  Ocp ocp = distinctWeightsOcp();
  const TaskConfig task = paperTask();
  const double t = 2000 * 0.001;  // the closed loop's cycle 2000
  setNodeTargets(ocp, task, t);
  for (int k = 0; k < 5; ++k) {
    EXPECT_LT((target(ocp, k) - circle(2.0 + k * 0.04)).norm(), 1e-12) << "node " << k;
    EXPECT_EQ(trackingWeight(ocp, k), 30.0) << "node " << k;
  }
  // The terminal node shares running node N-1's target, with its own weight.
  EXPECT_LT((target(ocp, 5) - circle(2.0 + 4 * 0.04)).norm(), 1e-12);
  EXPECT_GT((target(ocp, 5) - circle(2.0 + 5 * 0.04)).norm(), 1e-3);
  EXPECT_EQ(trackingWeight(ocp, 5), 31.0);
}

TEST(Scenario, PerNodeScheduleGivesEachNodeThePhaseOfItsOwnTime) {
  Ocp ocp = distinctWeightsOcp();
  TaskConfig task = paperTask();
  task.schedule = Schedule::PerNode;
  // Nodes 0..2 lie before the start (1.9, 1.94, 1.98 s), nodes 3..5 after it.
  setNodeTargets(ocp, task, 1.9);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(target(ocp, k), kStart) << "node " << k;
    EXPECT_EQ(trackingWeight(ocp, k), 1.0) << "node " << k;
  }
  for (int k = 3; k <= 5; ++k)
    EXPECT_LT((target(ocp, k) - circle(1.9 + k * 0.04)).norm(), 1e-12) << "node " << k;
  EXPECT_EQ(trackingWeight(ocp, 4), 30.0);
  EXPECT_EQ(trackingWeight(ocp, 5), 31.0);  // the terminal node at t + N dt, its own weight
}

// A trajectory file with quaternions gives every node its orientation
// reference on the positions' clock: the start's before the task starts, the
// node's time after it, the terminal node at running node N-1's.
TEST(Scenario, TrajectoryOrientationsBecomeTheNodesOrientationReferences) {
  const Config c = loadConfig(std::string(MPC_SOURCE_DIR) + "/configs/panda.json",
                              {"task.type=trajectory", "task.file=trajectories/panda_eight.csv",
                               "ocp.weights.ee_orientation=1"});
  ASSERT_TRUE(c.task.motion->hasOrientation());
  Ocp ocp(assemble(c).dynamics, c.ocp);
  const int N = ocp.horizon();
  const Term<EeOrientation> orientation = *ocp.term<EeOrientation>();
  auto reference = [&](int k) { return ocp.termParams(orientation, k).reference(); };
  auto expectReference = [&](int k, const Eigen::Quaterniond& q) {
    EXPECT_LT(reference(k).angularDistance(q), 1e-12) << "node " << k;
  };
  setNodeTargets(ocp, c.task, 1.5);
  for (int k = 0; k <= N; ++k) expectReference(k, c.task.motion->orientation(0));
  const double t = 3.2;
  setNodeTargets(ocp, c.task, t);
  for (int k = 0; k <= N; ++k)
    expectReference(k, c.task.motion->orientation(t + std::min(k, N - 1) * ocp.dt() -
                                                  c.task.start_s));
  EXPECT_GT(reference(0).angularDistance(reference(N - 1)), 1e-3);
}

// The closed loop scores a cycle by node 0's terms after setNodeTargets: the
// tracking term at the cycle's target (the start point on both sides of the
// start) with the weight of the cycle's phase.
TEST(Scenario, TheRecordedRunningCostFollowsTheCyclesPhase) {
  Ocp ocp = distinctWeightsOcp();
  const TaskConfig task = paperTask();
  const Vec x = ocp.initialState();
  const auto data = ocp.createData();
  const Vec u = ocp.gravity(*data, x.head(ocp.nu()));
  const int tracking = ocp.term<EePosition>()->index;
  setNodeTargets(ocp, task, 1.999);
  const double reaching = ocp.runningTerms(*data, x, u)[tracking];
  setNodeTargets(ocp, task, 2.0);
  const double following = ocp.runningTerms(*data, x, u)[tracking];
  EXPECT_GT(reaching, 0);
  EXPECT_DOUBLE_EQ(following, 30 * reaching);
}

}  // namespace
}  // namespace mpc
