#include "harness/loop/controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "harness/loop/closed_loop.h"
#include "harness_support.h"

namespace mpc {
namespace {

using test::shortCircle;

const std::string kWall = std::string(MPC_SOURCE_DIR) + "/configs/circle-wall.json";

Vec restState(const Config& c) {
  const long nv = c.initial_q.size();
  Vec x = Vec::Zero(2 * nv);
  x.head(nv) = c.initial_q;
  return x;
}

// The closed loop's plant alone (exact sensing and actuation, the defaults),
// driven by a controller of the test's: the torques it applies per cycle, nv
// each, as RunResult::torques_nm holds them.
std::vector<double> torquesOfAPlantDrivenBy(const Config& c, const Assembly& a,
                                            Controller& controller) {
  const mjModel* m = a.plant_arm->mj();
  MjDataPtr plant = a.plant_arm->makeData();
  mjData* d = plant.get();
  const int nv = a.arm->nv();
  mju_copy(d->qpos, c.initial_q.data(), nv);
  mj_forward(m, d);
  controller.reset(restState(c));
  std::vector<double> torques;
  Vec x(2 * nv);
  for (long i = 0; i < cycleCount(c.duration_s, m->opt.timestep); ++i) {
    mj_step1(m, d);
    x.head(nv) = Eigen::Map<const Vec>(d->qpos, nv);
    x.tail(nv) = Eigen::Map<const Vec>(d->qvel, nv);
    Vec u = controller.update(i * m->opt.timestep, x);
    u = u.cwiseMax(a.arm->torqueLower()).cwiseMin(a.arm->torqueUpper());
    torques.insert(torques.end(), u.data(), u.data() + nv);
    mju_copy(d->ctrl, u.data(), nv);
    mj_step2(m, d);
  }
  return torques;
}

TEST(Controller, UpdateGivesTheTorqueTheClosedLoopApplies) {
  for (const std::vector<std::string>& solver :
       {std::vector<std::string>{"task.score_from_s=0"},
        {"task.score_from_s=0", "solver.name=ddp", "solver.budget.iterations=2",
         "solver.feedback=true"}}) {
    const Config c = shortCircle(0.3, solver);
    const Assembly a = assemble(c);
    const RunResult run = runClosedLoop(c, a);
    ASSERT_EQ(run.metrics["status"], "ok");
    Controller controller(c, a);
    const std::vector<double> torques = torquesOfAPlantDrivenBy(c, a, controller);
    ASSERT_EQ(torques.size(), run.torques_nm.size()) << solver.back();
    for (size_t i = 0; i < torques.size(); ++i)
      ASSERT_EQ(torques[i], run.torques_nm[i]) << solver.back() << ", entry " << i;
  }
}

// Cycle i's state on a path away from x0, so that the problems change.
Vec stateAt(const Vec& x0, int i) {
  Vec x = x0;
  x.head(x.size() / 2).array() += 0.002 * i;
  x.tail(x.size() / 2).array() = 0.05 * std::sin(0.1 * i);
  return x;
}

std::vector<Vec> controls(Controller& controller, const Vec& x0, int cycles) {
  std::vector<Vec> us;
  for (int i = 0; i < cycles; ++i) us.push_back(controller.update(0.002 * i, stateAt(x0, i)));
  return us;
}

TEST(Controller, ResetRepeatsTheFirstRunExactly) {
  // AGD carries its moments, DDP its regularisation, the AL solvers their
  // multipliers (on the wall, where the constraint is active), all of them
  // the warm start: reset() must forget each.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {test::kCircle, "agd"}, {test::kCircle, "ddp"}, {kWall, "agd-al"}, {kWall, "ddp-al"}};
  for (const auto& [file, name] : cases) {
    const Config c = loadConfig(file, {"solver.name=" + name, "task.start_s=0",
                                       "solver.warmup_iterations=50"});
    const Vec x0 = restState(c);
    const Assembly a = assemble(c);
    Controller controller(c, a), fresh(c, a);
    fresh.reset(x0);
    const std::vector<Vec> expected = controls(fresh, x0, 40);
    controller.reset(x0);
    EXPECT_EQ(controls(controller, x0, 40), expected) << name;
    // Carried on without a reset the solver starts from elsewhere: the
    // comparison above can fail.
    EXPECT_NE(controls(controller, x0, 40), expected) << name;
    controller.reset(x0);
    EXPECT_EQ(controls(controller, x0, 40), expected) << name << " after a second reset";
  }
}

TEST(Controller, AnOnTimeSolutionIsDeliveredAtOnceALateOneACycleLate) {
  const Config on_time_config = shortCircle(0.3, {"task.start_s=0"});
  const Vec x0 = restState(on_time_config);
  Controller on_time(on_time_config, assemble(on_time_config));
  on_time.reset(x0);
  const Vec& u = on_time.update(0, stateAt(x0, 1));
  EXPECT_EQ(u, on_time.trajectory().us[0]);
  EXPECT_EQ(on_time.delivered(), on_time.trajectory().us[0]);

  // 1 us: every solve is late; the plant gets the solution before it.
  const Config late_config = shortCircle(
      0.3, {"task.start_s=0", "solver.budget.mode=wall_clock", "solver.budget.wall_us=1"});
  Controller late(late_config, assemble(late_config));
  late.reset(x0);
  const Vec before = late.delivered();
  const Vec u_late = late.update(0, stateAt(x0, 1));
  ASSERT_TRUE(late.missedDeadline());
  EXPECT_EQ(u_late, before);
  EXPECT_NE(u_late, late.trajectory().us[0]);
  EXPECT_EQ(late.delivered(), late.trajectory().us[0]) << "delivered after the cycle's torque";
}

TEST(Controller, FeedbackCorrectsALateSolutionForTheNewState) {
  const Config c = shortCircle(0.3, {"task.start_s=0", "solver.name=ddp",
                                     "solver.budget.mode=wall_clock", "solver.budget.wall_us=1",
                                     "solver.feedback=true"});
  const Vec x0 = restState(c);
  Controller late(c, assemble(c));
  late.reset(x0);
  ASSERT_FALSE(late.solver().feedbackGains().empty());
  const Vec u0 = late.delivered(), solution_x0 = late.trajectory().xs[0];
  const Mat K = late.solver().feedbackGains()[0];
  const Vec x = stateAt(x0, 3);
  const Vec u = late.update(0, x);
  EXPECT_TRUE(late.feedbackUsed());
  EXPECT_LT((u - (u0 + K * (x - solution_x0))).norm(), 1e-9 * u.norm());
  EXPECT_GT((u - u0).norm(), 1e-6) << "the state moved: the correction is not zero";
}

TEST(Controller, BadInputAndCallsOutOfOrderThrow) {
  const Config c = shortCircle(0.3, {"solver.warmup_iterations=0"});
  const Vec x0 = restState(c);
  const Assembly a = assemble(c);
  Controller controller(c, a);
  EXPECT_THROW(controller.update(0, x0), std::logic_error) << "before reset()";
  EXPECT_THROW(controller.lastSolve(), std::logic_error) << "no solve yet";
  EXPECT_EQ(controller.reset(x0), nullptr) << "warm-up skipped";
  EXPECT_THROW(controller.update(0, x0.head(3)), std::invalid_argument);
  Vec bad = x0;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(controller.update(0, bad), std::invalid_argument);
  EXPECT_THROW(controller.update(std::numeric_limits<double>::infinity(), x0),
               std::invalid_argument);
  EXPECT_THROW(controller.setIterations(5), std::logic_error) << "not equal_compute";
  EXPECT_NO_THROW(controller.update(0, x0));
  EXPECT_EQ(controller.lastSolve().iterations, 8);

  const Config equal_config = shortCircle(0.3, {"solver.budget.mode=equal_compute"});
  Controller equal(equal_config, assemble(equal_config));
  equal.reset(x0);
  EXPECT_THROW(equal.update(0, x0), std::logic_error) << "no calibrated count";
  EXPECT_THROW(equal.setIterations(0), std::invalid_argument);
  equal.setIterations(3);
  equal.update(0, x0);
  EXPECT_EQ(equal.lastSolve().iterations, 3);

  SolverConfig unknown = c.solver;
  unknown.name = "sqp";
  EXPECT_THROW(Controller(c, a, unknown), std::invalid_argument);
}

TEST(Controller, APosedProblemSolvesAsAFreshSolverWould) {
  // What the calibration times: the same solve whatever was solved before.
  const Config c = shortCircle(0.3, {"task.start_s=0"});
  const Vec x0 = restState(c);
  const Assembly a = assemble(c);
  Controller controller(c, a);
  controller.reset(x0);
  const SampledProblem problem{0.1, stateAt(x0, 5), controller.trajectory()};
  controls(controller, x0, 10);
  controller.pose(problem);
  const double cost = controller.solve(Budget{5, 0, 0}).cost;
  const Trajectory solution = controller.trajectory();
  Controller fresh(c, a);
  fresh.pose(problem);
  EXPECT_EQ(fresh.solve(Budget{5, 0, 0}).cost, cost);
  EXPECT_EQ(fresh.trajectory().us, solution.us);
}

}  // namespace
}  // namespace mpc
