#include "solvers/ddp_al.h"

#include <gtest/gtest.h>

#include <iostream>

#include "harness/app/config.h"
#include "solvers/registry.h"
#include "tests/constraint_support.h"
#include "tests/harness_support.h"
#include "tests/support.h"

namespace mpc {
namespace {

TEST(DdpAl, ParametersAreCheckedAndDdpsPassThrough) {
  try {
    makeSolver("ddp-al", {{"reg_mn", 1e-6}});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "solver.params.reg_mn: unknown key");
  }
  const nlohmann::json p = makeSolver("ddp-al", {{"reg_min", 1e-6}})->parameters();
  EXPECT_EQ(p["reg_min"], 1e-6);
  EXPECT_EQ(p["multiplier_update_every"], 1);
  EXPECT_EQ(makeSolver("agd-al")->parameters()["multiplier_update_every"], 4);
}

// A wall the arm never reaches: the penalty is zero with zero gradient and
// Hessian on every node, so the augmented iterations are ddp-box's, bit for bit.
TEST(DdpAl, WithAnInactiveConstraintItsIteratesAreDdpBoxs) {
  const Config c = loadConfig(test::kWall, {"constraints[0].planes=[{\"normal\": [0, 0, -1], "
                                            "\"offset_m\": 10}]"});
  OpenLoopProblem p = test::openLoopAssembled(c);
  Trajectory a = p.guess, b = p.guess;
  const SolveResult ra = makeSolver("ddp-box")->solve(p.ocp, a, Budget{10});
  const SolveResult rb = makeSolver("ddp-al")->solve(p.ocp, b, Budget{10});
  ASSERT_EQ(ra.trace.size(), rb.trace.size());
  for (size_t i = 0; i < ra.trace.size(); ++i) {
    EXPECT_EQ(ra.trace[i].cost, rb.trace[i].cost) << "iteration " << i;
    EXPECT_EQ(ra.trace[i].grad_norm, rb.trace[i].grad_norm) << "iteration " << i;
  }
  for (int k = 0; k < p.ocp.horizon(); ++k) EXPECT_EQ(a.us[k], b.us[k]) << "node " << k;
}

// One solver object on the iiwa's problem and then on the UR5e's, with the
// same one row (a plane both violate): the UR5e's solve starts afresh, as a
// new solver's does (its multipliers and the Jacobian's columns are the
// iiwa's otherwise).
TEST(DdpAl, AnotherModelsProblemWithTheSameRowsStartsAfresh) {
  const std::string plane =
      "constraints=[{\"type\": \"ee_half_spaces\", \"planes\": [{\"normal\": [0, 0, 1], "
      "\"offset_m\": -10}]}]";
  OpenLoopProblem iiwa = test::openLoopAssembled(loadConfig(test::kWall, {plane}));
  OpenLoopProblem ur5e = test::openLoopAssembled(
      loadConfig(std::string(MPC_SOURCE_DIR) + "/configs/ur5e.json", {plane}));
  auto reused = makeSolver("ddp-al"), fresh = makeSolver("ddp-al");
  Trajectory a = iiwa.guess;
  reused->solve(iiwa.ocp, a, Budget{3});
  Trajectory b = ur5e.guess, c = ur5e.guess;
  reused->solve(ur5e.ocp, b, Budget{3});
  fresh->solve(ur5e.ocp, c, Budget{3});
  for (int k = 0; k < ur5e.ocp.horizon(); ++k) EXPECT_EQ(b.us[k], c.us[k]) << "node " << k;
}

// L(U) = J(U) + sum_k P_k at the AL's current multipliers and penalty.
double merit(const Ocp& ocp, AugmentedLagrangian& al, const std::vector<Vec>& us) {
  std::vector<Vec> xs(ocp.horizon() + 1);
  const auto data = ocp.createData();
  const double cost = ocp.rollout(*data, us, xs);
  return cost + al.evaluate(*data, xs);
}

// t: the unconstrained optimum (20 ddp iterations), rolled out into data; al
// begun there with one multiplier update.
void updatedAtTheUnconstrainedOptimum(OpenLoopProblem& p, OcpData& data, Trajectory& t,
                                      AugmentedLagrangian& al) {
  makeSolver("ddp")->solve(p.ocp, t, Budget{20});
  al.begin(p.ocp);
  p.ocp.rollout(data, t.us, t.xs);
  al.evaluate(data, t.xs);
  al.iterationDone(0);
}

class AugmentedLagrangianDerivatives : public testing::TestWithParam<test::ConstrainedProblem> {};

// At a point where the constraint is violated and the multipliers are
// nonzero (the unconstrained optimum after one update), the gradient over
// the last calcDiff (ddp-al's) and the adjoint gradient (agd-al's) are L's,
// against central differences.
TEST_P(AugmentedLagrangianDerivatives, GradientsAreTheMeritsBothWays) {
  OpenLoopProblem p = test::openLoopAssembled(loadConfig(GetParam().config, GetParam().overrides));
  Trajectory t = p.guess;
  AugmentedLagrangian al(1);
  const auto data = p.ocp.createData();
  updatedAtTheUnconstrainedOptimum(p, *data, t, al);
  double largest = 0;
  for (const Vec& l : al.multipliers()) largest = std::max(largest, l.maxCoeff());
  ASSERT_GT(largest, 0) << "no multiplier: the constraint is not violated";

  const int N = p.ocp.horizon(), nu = p.ocp.nu();
  std::vector<Vec> over_calc_diff(N, Vec(nu)), adjoint(N, Vec(nu));
  p.ocp.rollout(*data, t.us, t.xs);
  al.evaluate(*data, t.xs);
  p.ocp.calcDiff(*data, t.xs, t.us, false);
  p.ocp.gradientOverCalcDiff(*data, over_calc_diff, t.xs, &al);
  p.ocp.gradient(*data, t.xs, t.us, adjoint, &al);
  const double h = 1e-6;
  double worst = 0, scale = 0, between = 0;
  for (int k = 0; k < N; ++k) {
    between = std::max(between, (over_calc_diff[k] - adjoint[k]).cwiseAbs().maxCoeff());
    for (int i = 0; i < nu; ++i) {
      std::vector<Vec> plus = t.us, minus = t.us;
      plus[k][i] += h;
      minus[k][i] -= h;
      const double fd = (merit(p.ocp, al, plus) - merit(p.ocp, al, minus)) / (2 * h);
      worst = std::max(worst, std::abs(fd - over_calc_diff[k][i]));
      scale = std::max(scale, std::abs(fd));
    }
  }
  EXPECT_LT(worst, 1e-6 * scale) << "scale " << scale;
  EXPECT_LT(between, 1e-12 * scale);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, AugmentedLagrangianDerivatives,
                         testing::ValuesIn(test::constrainedProblems()),
                         [](const auto& info) { return std::string(info.param.name); });

// The joint family's rows are linear in x, so the Gauss-Newton Hessian
// mu (dg/dx)^T (dg/dx) is P_k's exact Hessian away from the kink at
// lambda + mu g = 0: against second differences of the trial penalty.
TEST(AugmentedLagrangian, GaussNewtonIsThePenaltysHessianOnLinearRows) {
  const test::ConstrainedProblem joint = test::constrainedProblems()[1];
  OpenLoopProblem p = test::openLoopAssembled(loadConfig(joint.config, joint.overrides));
  Trajectory t = p.guess;
  AugmentedLagrangian al(1);
  const auto data = p.ocp.createData();
  updatedAtTheUnconstrainedOptimum(p, *data, t, al);
  const int N = p.ocp.horizon(), nx = p.ocp.nx();
  const DynamicsData& d = *data->node(N).dyn;
  Vec lx = Vec::Zero(nx);
  Mat lxx = Mat::Zero(nx, nx);
  al.addGaussNewton(N, d, t.xs[N], lx, lxx);
  ASSERT_GT(lxx.norm(), 0) << "the penalty is not active at the last node";
  const double h = 1e-4;
  const auto penalty = [&](const Vec& x) { return al.trialValue(N, d, x); };
  for (int i = 0; i < nx; ++i) {
    Vec plus = t.xs[N], minus = t.xs[N];
    plus[i] += h;
    minus[i] -= h;
    EXPECT_NEAR((penalty(plus) - penalty(minus)) / (2 * h), lx[i], 1e-6 * lx.norm() + 1e-12);
    for (int j = 0; j < nx; ++j) {
      Vec pp = plus, pm = plus, mp = minus, mm = minus;
      pp[j] += h;
      pm[j] -= h;
      mp[j] += h;
      mm[j] -= h;
      const double fd = (penalty(pp) - penalty(pm) - penalty(mp) + penalty(mm)) / (4 * h * h);
      EXPECT_NEAR(fd, lxx(i, j), 1e-5 * lxx.norm()) << i << ", " << j;
    }
  }
}

class DdpAlOpenLoop : public testing::TestWithParam<test::ConstrainedProblem> {};

// The scenario's open-loop problem against Ipopt's converged constrained
// optimum, with the defaults: within 1 % at max violation <= 1e-3 from 3
// iterations (measured: wall +0.8 % at 7.7e-4 m, joint limit +0.5 % at 0),
// and converged (|dL/dU| <= 1e-9) to the optimum in 12 and 21 iterations.
TEST_P(DdpAlOpenLoop, ReachesIpoptsConstrainedOptimum) {
  OpenLoopProblem p = test::openLoopAssembled(loadConfig(GetParam().config, GetParam().overrides));
  Trajectory ipopt = p.guess;
  ASSERT_EQ(makeSolver("ipopt")->solve(p.ocp, ipopt, Budget{300, 0, 1e-9}).status,
            SolveStatus::Converged);
  const auto data = p.ocp.createData();
  const double optimum = p.ocp.rollout(*data, ipopt.us, ipopt.xs);

  Trajectory t = p.guess;
  EXPECT_EQ(makeSolver("ddp-al")->solve(p.ocp, t, Budget{3}).iterations, 3);
  double cost = p.ocp.rollout(*data, t.us, t.xs);
  EXPECT_NEAR(cost, optimum, 0.01 * std::abs(optimum));
  EXPECT_LE(test::maxViolation(p.ocp, t.us), 1e-3);
  std::cout << GetParam().name << ": Ipopt J* = " << optimum << ", ddp-al at 3 iterations J = "
            << cost << ", violation " << test::maxViolation(p.ocp, t.us) << "\n";

  t = p.guess;
  const SolveResult r = makeSolver("ddp-al")->solve(p.ocp, t, Budget{30, 0, 1e-9});
  EXPECT_EQ(r.status, SolveStatus::Converged);
  cost = p.ocp.rollout(*data, t.us, t.xs);
  EXPECT_NEAR(cost, optimum, 1e-5 * std::abs(optimum));
  EXPECT_LE(test::maxViolation(p.ocp, t.us), 1e-6);
  std::cout << "converged in " << r.iterations << " iterations, J = " << cost << "\n";
}

INSTANTIATE_TEST_SUITE_P(Scenarios, DdpAlOpenLoop, testing::ValuesIn(test::constrainedProblems()),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace mpc
