#include "solvers/ddp_box.h"

#include <gtest/gtest.h>

#include <iostream>

#include "harness/app/config.h"
#include "harness/loop/assembly.h"
#include "harness/loop/scenario.h"
#include "solvers/registry.h"
#include "support.h"

namespace mpc {
namespace {

const std::string kTorqueLimited =
    std::string(MPC_SOURCE_DIR) + "/configs/circle-torque-limited.json";

Budget iterationsOf(int iterations, double tolerance = 0) {
  Budget b;
  b.iterations = iterations;
  b.tolerance = tolerance;
  return b;
}

// The paper OCP of tests/support.h with the given control bounds.
Ocp boundedPaperOcp(const ControlBounds& bounds) {
  Ocp plain = test::paperOcp();
  OcpSettings settings = plain.settings();
  settings.control_bounds = bounds;
  Ocp ocp(makeDynamicsProvider("analytic", test::arm()), settings);
  for (int k = 0; k <= ocp.horizon(); ++k) test::setTarget(ocp, k, test::target(plain, k));
  return ocp;
}

double largestViolation(const Ocp& ocp, const Trajectory& t) {
  double worst = 0;
  for (const Vec& u : t.us) worst = std::max(worst, boundViolation(ocp.controlBounds(), u));
  return worst;
}

TEST(DdpBox, WithoutActiveBoundsItsIteratesAreDdpsBitForBit) {
  Ocp free = test::paperOcp();
  const Vec wide = Vec::Constant(free.nu(), 1e4);
  Ocp wide_box = boundedPaperOcp({-wide, wide});
  Trajectory a = test::gravityGuess(free), b = test::gravityGuess(wide_box);
  DdpSolver ddp;
  DdpBoxSolver box;
  const SolveResult ra = ddp.solve(free, a, iterationsOf(30));
  const SolveResult rb = box.solve(wide_box, b, iterationsOf(30));
  ASSERT_EQ(ra.trace.size(), rb.trace.size());
  for (size_t i = 0; i < ra.trace.size(); ++i) {
    EXPECT_EQ(ra.trace[i].cost, rb.trace[i].cost) << "iteration " << i;
    EXPECT_EQ(ra.trace[i].grad_norm, rb.trace[i].grad_norm) << "iteration " << i;
  }
  for (int k = 0; k < free.horizon(); ++k) {
    EXPECT_EQ(a.us[k], b.us[k]) << "node " << k;
    EXPECT_EQ(ddp.feedbackGains()[k], box.feedbackGains()[k]) << "node " << k;
  }
}

TEST(DdpBox, ClampedJointsGetNoFeedbackAndEveryIterateIsFeasible) {
  const Vec limit = Vec::Constant(7, 5.0);
  Ocp ocp = boundedPaperOcp({-limit, limit});
  Trajectory t = test::gravityGuess(ocp);
  DdpBoxSolver box;
  for (int i = 0; i < 20; ++i) {
    box.solve(ocp, t, iterationsOf(1));
    EXPECT_EQ(largestViolation(ocp, t), 0) << "iteration " << i;
  }
  // After 20 iterations the iterate holds some joints at +-5 N m; the
  // backward pass at it (a huge tolerance stops the solve right after it)
  // gives those rows no gain.
  box.solve(ocp, t, iterationsOf(1, 1e9));
  int held = 0;
  for (int k = 0; k < ocp.horizon(); ++k)
    for (int j = 0; j < ocp.nu(); ++j) {
      if (std::abs(t.us[k][j]) < 5.0) continue;
      ++held;
      EXPECT_EQ(box.feedbackGains()[k].row(j).norm(), 0) << "node " << k << " joint " << j;
    }
  EXPECT_GT(held, 0);
}

// The scenario's open-loop problem (x0 = (q0, 0) at the circle's start) and
// the states a bounded MPC passes through after it: each next problem starts
// where the previous one's bounded optimum ends (N dt = 0.2 s later), with
// the targets of that time. At each, ddp-box from the clamped gravity guess
// reaches Ipopt's bounded optimum (tol 1e-10) within 1 %.
TEST(DdpBox, ReachesIpoptsBoundedOptimumWithinOnePercentOnTheScenario) {
  const Config c = loadConfig(kTorqueLimited);
  ASSERT_TRUE(c.ocp.control_bounds.enabled());
  const Assembly a = assemble(c);
  Vec x0 = Vec::Zero(2 * a.arm->nv());
  x0.head(a.arm->nv()) = c.initial_q;
  double t0 = c.task.start_s;
  int active_problems = 0;
  for (int problem = 0; problem < 5; ++problem, t0 += c.ocp.horizon * c.ocp.dt_s) {
    Ocp ocp(a.dynamics, c.ocp);
    ocp.setInitialState(x0);
    setNodeTargets(ocp, c.task, t0);
    const auto data = ocp.createData();
    const Trajectory guess = Trajectory::constant(ocp, ocp.gravity(*data, x0.head(ocp.nu())));

    Trajectory reference = guess;
    auto ipopt = makeSolver("ipopt");
    ASSERT_EQ(ipopt->solve(ocp, reference, iterationsOf(500, 1e-10)).status,
              SolveStatus::Converged);
    Trajectory unbounded = guess;
    makeSolver("ddp")->solve(ocp, unbounded, iterationsOf(100, 1e-9));
    active_problems += largestViolation(ocp, unbounded) > 1e-3;

    Trajectory t = guess;
    DdpBoxSolver box;
    const SolveResult r = box.solve(ocp, t, iterationsOf(200, 1e-9));
    const double optimum = ocp.rollout(*data, reference.us, reference.xs);
    int needed = -1;
    for (size_t i = 0; i < r.trace.size() && needed < 0; ++i)
      if (r.trace[i].cost <= optimum + 0.01 * std::abs(optimum)) needed = static_cast<int>(i) + 1;
    std::cout << "t0 = " << t0 << " s: Ipopt " << optimum << ", ddp-box " << r.cost << " ("
              << toString(r.status) << " after " << r.iterations << "), within 1 % after "
              << needed << " iterations; unconstrained violation "
              << largestViolation(ocp, unbounded) << " N m\n";
    EXPECT_LE(r.cost, optimum + 0.01 * std::abs(optimum)) << "t0 = " << t0;
    EXPECT_GT(needed, 0);
    EXPECT_EQ(largestViolation(ocp, t), 0);
    x0 = reference.xs.back();
  }
  EXPECT_GT(active_problems, 0) << "the cut must bind on the scenario's problems";
}

TEST(AgdProjection, ProjectedControlsStayInTheBoxAndUnprojectedOnesLeaveIt) {
  const Vec limit = Vec::Constant(7, 5.0);
  Ocp ocp = boundedPaperOcp({-limit, limit});
  Trajectory projected = test::gravityGuess(ocp), plain = projected;
  auto agd = makeSolver("agd", {{"project_controls", true}});
  for (int i = 0; i < 50; ++i) {
    agd->solve(ocp, projected, iterationsOf(8));
    EXPECT_EQ(largestViolation(ocp, projected), 0) << "solve " << i;
  }
  makeSolver("agd")->solve(ocp, plain, iterationsOf(400));
  EXPECT_GT(largestViolation(ocp, plain), 1.0);
  EXPECT_EQ(makeSolver("agd", {{"project_controls", true}})->parameters()["project_controls"],
            true);
}

}  // namespace
}  // namespace mpc
