#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "problems/analytic.h"
#include "solvers/ipopt.h"
#include "solvers/registry.h"
#include "tests/support.h"

namespace {

using mpc::test::gravityGuess;

// The paper OCP (or one of another horizon, on another arm) half a second
// into the circle: node k tracks the target at t_k = 2.5 s + k dt.
mpc::Ocp circleOcp(std::shared_ptr<const mpc::ArmModel> model = mpc::test::arm(),
                   int horizon = 5, double dt_s = 0.04) {
  mpc::OcpSettings settings;
  settings.horizon = horizon;
  settings.dt_s = dt_s;
  mpc::Ocp ocp(mpc::makeDynamicsProvider("analytic", std::move(model)), settings);
  for (int k = 0; k <= horizon; ++k)
    mpc::test::setTarget(ocp, k, mpc::test::circleTarget(2.5 + k * dt_s));
  return ocp;
}

mpc::Budget budget(int iterations, double tolerance, double wall_us = 0) {
  mpc::Budget b;
  b.iterations = iterations;
  b.tolerance = tolerance;
  b.wall_us = wall_us;
  return b;
}

// |dJ/dU| of the single-shooting problem at the rollout of us.
double shootingGradientNorm(mpc::Ocp& ocp, const std::vector<mpc::Vec>& us) {
  std::vector<mpc::Vec> xs(ocp.horizon() + 1), grad(ocp.horizon());
  const auto data = ocp.createData();
  ocp.rollout(*data, us, xs);
  ocp.calcDiff(*data, xs, us, false);
  ocp.gradientOverCalcDiff(*data, grad, xs);
  double squared = 0;
  for (const auto& g : grad) squared += g.squaredNorm();
  return std::sqrt(squared);
}

// A solver's converged cost on the paper OCP from the gravity warm start.
double convergedCost(const std::string& solver, const nlohmann::json& params,
                     const mpc::Budget& b) {
  auto ocp = circleOcp();
  auto trajectory = gravityGuess(ocp);
  const auto result = mpc::makeSolver(solver, params)->solve(ocp, trajectory, b);
  EXPECT_EQ(result.status, mpc::SolveStatus::Converged) << solver << " " << params.dump();
  return result.cost;
}

TEST(Ipopt, ConvergesToKktToleranceWithVanishingShootingGradient) {
  auto ocp = circleOcp();
  auto trajectory = gravityGuess(ocp);
  const double initial_gradient = shootingGradientNorm(ocp, trajectory.us);

  const auto result = mpc::makeSolver("ipopt")->solve(ocp, trajectory, budget(500, 1e-8));

  ASSERT_EQ(result.status, mpc::SolveStatus::Converged);
  EXPECT_LE(result.grad_norm, 1e-8);
  EXPECT_LT(result.cost, result.initial_cost);
  ASSERT_EQ(result.trace.size(), static_cast<size_t>(result.iterations));
  EXPECT_GT(result.iterations, 0);
  EXPECT_GT(result.times.derivatives_us, 0);
  EXPECT_GT(result.times.rollout_us, 0);
  EXPECT_NEAR(result.times.total(), result.elapsed_us, 1e-6 * result.elapsed_us);
  // The returned trajectory is the rollout of the returned controls.
  std::vector<mpc::Vec> xs(ocp.horizon() + 1);
  const auto data = ocp.createData();
  EXPECT_EQ(ocp.rollout(*data, trajectory.us, xs), result.cost);
  for (int k = 0; k <= ocp.horizon(); ++k) EXPECT_EQ(xs[k], trajectory.xs[k]) << "node " << k;
  EXPECT_LE(shootingGradientNorm(ocp, trajectory.us), 1e-6 * initial_gradient);
}

// L-BFGS needs ~420 iterations for a KKT error of 1e-6 and then stalls above
// 1e-6 (see ipopt.h), so it is held to 1e-6. Its cost may then be off by up to
// |g|^2 / lambda_min(luu) = (1e-6)^2 / 4e-6 = 2.5e-7, 1e-6 of the optimum;
// the bound leaves a factor 10.
TEST(Ipopt, GaussNewtonAndLimitedMemoryReachTheSameOptimum) {
  const double gauss_newton =
      convergedCost("ipopt", {{"hessian", "gauss-newton"}}, budget(500, 1e-8));
  const double limited_memory =
      convergedCost("ipopt", {{"hessian", "limited-memory"}}, budget(2000, 1e-6));
  EXPECT_NEAR(limited_memory, gauss_newton, 1e-5 * gauss_newton);
}

TEST(Ipopt, OptimumAgreesWithDdp) {
  const double ipopt = convergedCost("ipopt", nlohmann::json::object(), budget(500, 1e-8));
  const double ddp = convergedCost("ddp", nlohmann::json::object(), budget(50, 1e-10));
  EXPECT_NEAR(ipopt, ddp, 1e-6 * ddp);
}

TEST(Ipopt, WarmStartAtTheOptimumNeedsNoFurtherProgress) {
  auto ocp = circleOcp();
  auto trajectory = gravityGuess(ocp);
  auto solver = mpc::makeSolver("ipopt");
  const auto first = solver->solve(ocp, trajectory, budget(500, 1e-8));
  ASSERT_EQ(first.status, mpc::SolveStatus::Converged);
  const auto second = solver->solve(ocp, trajectory, budget(500, 1e-8));
  EXPECT_EQ(second.status, mpc::SolveStatus::Converged);
  EXPECT_LE(second.iterations, 1);
  EXPECT_NEAR(second.initial_cost, first.cost, 1e-12 * first.cost);
  EXPECT_NEAR(second.cost, first.cost, 1e-9 * first.cost);
}

// The paper OCP with every control bounded to +-5 N m, far below the
// gravity torque of the shoulder joints, so the optimum must saturate some.
mpc::Ocp boundedOcp(double limit) {
  auto ocp = circleOcp();
  mpc::OcpSettings settings = ocp.settings();
  settings.control_bounds = {mpc::Vec::Constant(ocp.nu(), -limit),
                             mpc::Vec::Constant(ocp.nu(), limit)};
  mpc::Ocp bounded(mpc::makeDynamicsProvider("analytic", mpc::test::arm()), settings);
  for (int k = 0; k <= ocp.horizon(); ++k)
    mpc::test::setTarget(bounded, k, mpc::test::target(ocp, k));
  return bounded;
}

TEST(Ipopt, ControlBoundsHoldAndSomeAreActive) {
  const double limit = 5.0;
  auto free = circleOcp();
  auto unbounded = gravityGuess(free);
  const auto free_result = mpc::makeSolver("ipopt")->solve(free, unbounded, budget(500, 1e-8));
  ASSERT_EQ(free_result.status, mpc::SolveStatus::Converged);
  double largest = 0;
  for (const auto& u : unbounded.us) largest = std::max(largest, u.cwiseAbs().maxCoeff());
  ASSERT_GT(largest, limit) << "the unconstrained optimum must exceed the limit";

  auto ocp = boundedOcp(limit);
  auto trajectory = gravityGuess(ocp);
  const auto result = mpc::makeSolver("ipopt")->solve(ocp, trajectory, budget(500, 1e-8));
  EXPECT_EQ(result.status, mpc::SolveStatus::Converged);
  int active = 0;
  for (const auto& u : trajectory.us) {
    EXPECT_LE(u.cwiseAbs().maxCoeff(), limit + 1e-8);
    active += (u.cwiseAbs().array() >= limit - 1e-6).count();
  }
  EXPECT_GT(active, 0);
  EXPECT_GT(result.cost, free_result.cost);
}

// At Ipopt's bounded optimum the single-shooting KKT conditions hold with
// Ipopt's bound multipliers z = z_L - z_U: dJ/du = z (stationarity), z >= 0
// on lower bounds and <= 0 on upper ones, z (u - bound) = 0 (complementarity).
TEST(Ipopt, BoundedOptimumSatisfiesKktWithItsBoundMultipliers) {
  const double limit = 5.0;
  auto ocp = boundedOcp(limit);
  auto trajectory = gravityGuess(ocp);
  mpc::IpoptSolver solver;
  ASSERT_EQ(solver.solve(ocp, trajectory, budget(500, 1e-10)).status,
            mpc::SolveStatus::Converged);
  std::vector<mpc::Vec> xs(ocp.horizon() + 1), grad(ocp.horizon());
  const auto data = ocp.createData();
  ocp.rollout(*data, trajectory.us, xs);
  ocp.calcDiff(*data, xs, trajectory.us, false);
  ocp.gradientOverCalcDiff(*data, grad, xs);
  ASSERT_EQ(solver.boundMultipliers().size(), grad.size());
  int active = 0;
  for (int k = 0; k < ocp.horizon(); ++k) {
    const mpc::Vec& u = trajectory.us[k];
    const mpc::Vec& z = solver.boundMultipliers()[k];
    for (int i = 0; i < ocp.nu(); ++i) {
      EXPECT_NEAR(grad[k][i], z[i], 1e-6) << "node " << k << " joint " << i;
      // z > 0 pushes up from the lower bound, z < 0 down from the upper one.
      const double gap = z[i] >= 0 ? u[i] + limit : limit - u[i];
      EXPECT_GE(gap, -1e-9);
      EXPECT_LE(std::abs(z[i]) * gap, 1e-6) << "node " << k << " joint " << i;
      active += std::abs(z[i]) > 1e-3;
    }
  }
  EXPECT_GT(active, 0);
}

TEST(Ipopt, IterationBudgetStopsAfterExactlyThatManyIterations) {
  auto ocp = circleOcp();
  auto trajectory = gravityGuess(ocp);
  const int k = 3;
  const auto result = mpc::makeSolver("ipopt")->solve(ocp, trajectory, budget(k, 1e-12));
  EXPECT_EQ(result.status, mpc::SolveStatus::MaxIterations);
  EXPECT_EQ(result.iterations, k);
  EXPECT_EQ(result.trace.size(), static_cast<size_t>(k));
  for (const auto& x : trajectory.xs) EXPECT_TRUE(x.allFinite());
}

TEST(Ipopt, AZeroToleranceRunPastConvergenceReportsNoFalseKktError) {
  // With nothing left to gain Ipopt falls into its restoration phase (measured
  // from iteration 117 on the paper OCP), whose own dual infeasibility of ~1000
  // is not the OCP's KKT error: the trace must not report it as one. (Back in
  // regular mode Ipopt's error at the same point reads up to 0.05: restoration
  // re-estimates the multipliers.)
  auto ocp = mpc::test::paperOcp();
  auto trajectory = gravityGuess(ocp);
  const auto result = mpc::makeSolver("ipopt")->solve(ocp, trajectory, budget(300, 0));
  ASSERT_GT(result.trace.size(), 20u);
  int unknown = 0, known = 0;
  for (size_t i = 10; i < result.trace.size(); ++i) {
    if (std::isnan(result.trace[i].grad_norm)) {
      ++unknown;
    } else {
      ++known;
      EXPECT_LT(result.trace[i].grad_norm, 0.1) << "iteration " << i + 1;
    }
  }
  EXPECT_GT(unknown, 0) << "the run never entered the restoration phase: this test tests nothing";
  EXPECT_GT(known, 100) << "regular-mode KKT errors must still be reported";
  EXPECT_NEAR(result.cost, result.trace[10].cost, 1e-12);
}

// Dynamics that fail as MuJoCo's would on a stack overflow, after a number
// of good calls to calc (values) or calcDiff (derivatives).
class FailingDynamics : public mpc::AnalyticDynamics {
 public:
  FailingDynamics(std::shared_ptr<const mpc::ArmModel> model, int good_calcs, int good_diffs)
      : AnalyticDynamics(std::move(model)), calcs_left_(good_calcs), diffs_left_(good_diffs) {}
  void calc(mpc::DynamicsData& d, const mpc::VecRef& x, const mpc::VecRef& u,
            double dt) const override {
    if (calcs_left_-- <= 0) throw mpc::MujocoError("Stack overflow");
    AnalyticDynamics::calc(d, x, u, dt);
  }
  void calcDiff(mpc::DynamicsData& d, const mpc::VecRef& x, const mpc::VecRef& u,
                double dt) const override {
    if (diffs_left_-- <= 0) throw mpc::MujocoError("Stack overflow");
    AnalyticDynamics::calcDiff(d, x, u, dt);
  }

 private:
  mutable int calcs_left_, diffs_left_;
};

TEST(Ipopt, AnExceptionFromTheOcpReachesTheCallerInsteadOfAFailedSolve) {
  // Ipopt itself would catch it and report a plain failure. The warm start's
  // rollout takes 5 calcs; every later one is Ipopt's, at its starting point
  // or in its line searches.
  const int many = 1000000;
  auto solver = mpc::makeSolver("ipopt");
  for (const auto& [good_calcs, good_diffs] :
       std::vector<std::pair<int, int>>{{many, 0}, {many, 12}, {5, many}, {23, many}}) {
    mpc::Ocp ocp(std::make_shared<FailingDynamics>(mpc::test::arm(), good_calcs, good_diffs),
                 mpc::OcpSettings{});
    for (int k = 0; k <= ocp.horizon(); ++k)
      mpc::test::setTarget(ocp, k, mpc::test::circleTarget(2.5 + k * 0.04));
    auto trajectory = gravityGuess(ocp);
    EXPECT_THROW(solver->solve(ocp, trajectory, budget(50, 1e-8)), mpc::MujocoError)
        << good_calcs << " calcs, " << good_diffs << " calcDiffs";
  }
  // The solver is fine afterwards.
  auto good = circleOcp();
  auto t = gravityGuess(good);
  EXPECT_EQ(solver->solve(good, t, budget(50, 1e-8)).status, mpc::SolveStatus::Converged);
}

TEST(Ipopt, WallClockBudgetStopsALongHorizon) {
  auto ocp = circleOcp(mpc::test::arm(), 40, 0.01);
  auto trajectory = gravityGuess(ocp);
  const auto result =
      mpc::makeSolver("ipopt")->solve(ocp, trajectory, budget(500, 1e-12, 2000));
  EXPECT_EQ(result.status, mpc::SolveStatus::WallClock);
  EXPECT_GT(result.iterations, 0);
  std::vector<mpc::Vec> xs(ocp.horizon() + 1);
  const auto data = ocp.createData();
  EXPECT_EQ(ocp.rollout(*data, trajectory.us, xs), result.cost);
}

TEST(Ipopt, BadParametersThrowNamingTheKey) {
  const auto message = [](const nlohmann::json& params) {
    try {
      mpc::makeSolver("ipopt", params);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message({{"hesian", "gauss-newton"}}).find("hesian"), std::string::npos);
  EXPECT_NE(message({{"hessian", "newton"}}).find("hessian"), std::string::npos);
  EXPECT_NE(message({{"verbosity", 13}}).find("verbosity"), std::string::npos);

  const nlohmann::json params = {
      {"hessian", "limited-memory"}, {"verbosity", 3}};
  EXPECT_EQ(mpc::makeSolver("ipopt", params)->parameters(), params);
}

TEST(Ipopt, VerbosityZeroPrintsNothingAndAboveZeroPrints) {
  const auto printed = [](int verbosity) {
    auto ocp = circleOcp();
    auto trajectory = gravityGuess(ocp);
    auto solver = mpc::makeSolver("ipopt", {{"verbosity", verbosity}});
    testing::internal::CaptureStdout();
    solver->solve(ocp, trajectory, budget(500, 1e-8));
    return testing::internal::GetCapturedStdout();
  };
  EXPECT_EQ(printed(0), "");
  EXPECT_NE(printed(5), "");
}

}  // namespace
