#include "solvers/ddp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solvers/registry.h"
#include "support.h"

namespace mpc {
namespace {

Budget toTolerance(double tolerance, int iterations) {
  Budget b;
  b.iterations = iterations;
  b.tolerance = tolerance;
  return b;
}

double rolledOutCost(Ocp& ocp, const std::vector<Vec>& us) {
  std::vector<Vec> xs(ocp.horizon() + 1);
  const auto data = ocp.createData();
  return ocp.rollout(*data, us, xs);
}

double gradientNorm(Ocp& ocp, const Trajectory& t) {
  const auto data = ocp.createData();
  ocp.calcDiff(*data, t.xs, t.us, false);
  std::vector<Vec> grad(ocp.horizon(), Vec(ocp.nu()));
  ocp.gradientOverCalcDiff(*data, grad, t.xs);
  double squared = 0;
  for (const Vec& g : grad) squared += g.squaredNorm();
  return std::sqrt(squared);
}

// The returned states must be the rollout of the returned controls from x0.
void expectFeasible(Ocp& ocp, const Trajectory& t) {
  std::vector<Vec> xs(ocp.horizon() + 1);
  const auto data = ocp.createData();
  ocp.rollout(*data, t.us, xs);
  ASSERT_EQ(t.xs.size(), xs.size());
  for (size_t k = 0; k < xs.size(); ++k)
    EXPECT_LE((t.xs[k] - xs[k]).norm(), 1e-12 * (1 + xs[k].norm())) << "node " << k;
}

// du_0*/dx_0 by central differences of converged solves from x0 +- eps e_i.
Mat solutionSensitivity(Ocp& ocp, const Trajectory& solution, const nlohmann::json& params,
                        double eps) {
  const Vec x0 = ocp.initialState();
  Mat sensitivity(ocp.nu(), ocp.nx());
  for (int i = 0; i < ocp.nx(); ++i) {
    Vec u0[2];
    for (int side = 0; side < 2; ++side) {
      Vec x = x0;
      x[i] += side == 0 ? eps : -eps;
      ocp.setInitialState(x);
      Trajectory t = solution;
      DdpSolver ddp;
      ddp.setParameters(params);
      EXPECT_EQ(ddp.solve(ocp, t, toTolerance(1e-12, 100)).status, SolveStatus::Converged);
      u0[side] = t.us[0];
    }
    sensitivity.col(i) = (u0[0] - u0[1]) / (2 * eps);
  }
  ocp.setInitialState(x0);
  return sensitivity;
}

TEST(Ddp, ConvergesOnThePaperProblemWithinThirtyIterations) {
  Ocp ocp = test::paperOcp();
  Trajectory t = test::gravityGuess(ocp);
  DdpSolver ddp;
  const SolveResult r = ddp.solve(ocp, t, toTolerance(1e-8, 30));
  EXPECT_EQ(r.status, SolveStatus::Converged);
  EXPECT_LE(r.iterations, 30);
  EXPECT_LE(r.grad_norm, 1e-8);
  EXPECT_LT(r.cost, r.initial_cost);
  EXPECT_EQ(static_cast<int>(r.trace.size()), r.iterations);
  // The reported norm is the true single-shooting gradient at the returned iterate.
  EXPECT_NEAR(gradientNorm(ocp, t), r.grad_norm, 1e-12);
  EXPECT_DOUBLE_EQ(rolledOutCost(ocp, t.us), r.cost);
  expectFeasible(ocp, t);
  EXPECT_GT(r.times.derivatives_us, 0);
  EXPECT_GT(r.times.algebra_us, 0);
  EXPECT_GT(r.times.rollout_us, 0);
}

TEST(Ddp, SolutionIsAStationaryLocalMinimumOfTheRolledOutCost) {
  Ocp ocp = test::paperOcp();
  Trajectory t = test::gravityGuess(ocp);
  const auto data = ocp.createData();
  ocp.rollout(*data, t.us, t.xs);
  const double initial_gradient = gradientNorm(ocp, t);
  DdpSolver ddp;
  ASSERT_EQ(ddp.solve(ocp, t, toTolerance(1e-10, 50)).status, SolveStatus::Converged);

  // Central differences with h = 1e-5 carry ~1e-10 truncation and ~1e-12
  // rounding error (J ~ 0.1); the bound leaves two orders of margin.
  const double h = 1e-5;
  const double cost = rolledOutCost(ocp, t.us);
  double fd_squared = 0;
  for (int k = 0; k < ocp.horizon(); ++k)
    for (int i = 0; i < ocp.nu(); ++i) {
      std::vector<Vec> us = t.us;
      us[k][i] += h;
      const double plus = rolledOutCost(ocp, us);
      us[k][i] -= 2 * h;
      fd_squared += std::pow((plus - rolledOutCost(ocp, us)) / (2 * h), 2);
    }
  EXPECT_LT(std::sqrt(fd_squared), 1e-7 * initial_gradient);

  // At |dU| = 1e-3 the curvature raises J by >= ~6e-8, far above the
  // first-order term (|g| |dU| <= 1e-13) and rounding (~1e-17).
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (double size : {1e-3, 1e-2}) {
    for (int trial = 0; trial < 30; ++trial) {
      std::vector<Vec> us = t.us;
      double norm_squared = 0;
      std::vector<Vec> direction(ocp.horizon(), Vec(ocp.nu()));
      for (Vec& d : direction) {
        for (int i = 0; i < ocp.nu(); ++i) d[i] = normal(rng);
        norm_squared += d.squaredNorm();
      }
      for (int k = 0; k < ocp.horizon(); ++k)
        us[k] += size / std::sqrt(norm_squared) * direction[k];
      EXPECT_GT(rolledOutCost(ocp, us), cost) << "|dU| = " << size << ", trial " << trial;
    }
  }
}

TEST(Ddp, IterationBudgetStopsAtExactlyThatManyIterations) {
  Ocp ocp = test::paperOcp();
  for (int iterations : {1, 2, 3}) {
    Trajectory t = test::gravityGuess(ocp);
    DdpSolver ddp;
    Budget b;
    b.iterations = iterations;
    const SolveResult r = ddp.solve(ocp, t, b);
    EXPECT_EQ(r.status, SolveStatus::MaxIterations);
    EXPECT_EQ(r.iterations, iterations);
    EXPECT_EQ(static_cast<int>(r.trace.size()), iterations);
    EXPECT_LT(r.cost, r.initial_cost);
    expectFeasible(ocp, t);
  }
}

TEST(Ddp, WallClockBudgetStopsTheSolve) {
  Ocp ocp = test::paperOcp();
  DdpSolver ddp;
  Trajectory warm_up = test::gravityGuess(ocp);
  ddp.solve(ocp, warm_up, toTolerance(1e-8, 30));
  ddp.reset();

  Trajectory t = test::gravityGuess(ocp);
  Budget b;
  b.iterations = 100000;  // ~5 s of iterations: only the clock can end this solve
  b.wall_us = 300;
  const SolveResult r = ddp.solve(ocp, t, b);
  EXPECT_EQ(r.status, SolveStatus::WallClock);
  EXPECT_GE(r.iterations, 1);
  EXPECT_LT(r.iterations, b.iterations);
  double slowest = 0, previous = 0;
  for (const IterationRecord& rec : r.trace) {
    slowest = std::max(slowest, rec.elapsed_us - previous);
    previous = rec.elapsed_us;
  }
  // The tracker stops before an iteration predicted to overrun, so only an
  // iteration slower than all before it overshoots; the 10 ms allow for the
  // scheduler of a busy machine and still fail a budget that is ignored.
  EXPECT_LT(r.elapsed_us, b.wall_us + 5 * slowest + 10000);
  expectFeasible(ocp, t);
}

TEST(Ddp, ConvergedWarmStartReturnsAtOnceWithGainsAtTheSolution) {
  Ocp ocp = test::paperOcp();
  Trajectory t = test::gravityGuess(ocp);
  DdpSolver ddp;
  ASSERT_EQ(ddp.solve(ocp, t, toTolerance(1e-8, 30)).status, SolveStatus::Converged);
  const std::vector<Mat> gains = ddp.feedbackGains();
  const Trajectory solution = t;

  DdpSolver fresh;
  const SolveResult r = fresh.solve(ocp, t, toTolerance(1e-8, 30));
  EXPECT_EQ(r.status, SolveStatus::Converged);
  EXPECT_EQ(r.iterations, 0);
  for (int k = 0; k < ocp.horizon(); ++k) {
    EXPECT_EQ(t.us[k], solution.us[k]);
    // Same iterate, same regularisation (both at reg_min): the same gains.
    EXPECT_LT(test::relativeError(fresh.feedbackGains()[k], gains[k]), 1e-12) << "node " << k;
  }
}

TEST(Ddp, FeedbackGainsHaveOneNuByNxMatrixPerNode) {
  Ocp ocp = test::paperOcp();
  Trajectory t = test::gravityGuess(ocp);
  DdpSolver ddp;
  ddp.solve(ocp, t, toTolerance(1e-8, 30));
  ASSERT_EQ(static_cast<int>(ddp.feedbackGains().size()), ocp.horizon());
  for (const Mat& K : ddp.feedbackGains()) {
    EXPECT_EQ(K.rows(), ocp.nu());
    EXPECT_EQ(K.cols(), ocp.nx());
    EXPECT_TRUE(K.allFinite());
  }
}

TEST(Ddp, FeedbackGainIsTheSensitivityOfTheSolutionWhereGaussNewtonIsExact) {
  // Target = the end effector at q0: every residual vanishes at u = g(q0), so
  // the costates are zero and the Gauss-Newton Hessians are the exact ones.
  // What is left between K_0 and du_0*/dx_0 is the regularisation (an error
  // of ~1e-4 at reg 1e-9, so it is set negligible) and the differences.
  Ocp ocp = test::paperOcp();
  const auto data = ocp.createData();
  ocp.calcDiff(*data, std::vector<Vec>(ocp.horizon() + 1, ocp.initialState()),
               std::vector<Vec>(ocp.horizon(), Vec::Zero(ocp.nu())), false);
  const Eigen::Vector3d reachable = data->node(ocp.horizon()).dyn->frame(0).pos;
  for (int k = 0; k <= ocp.horizon(); ++k) test::setTarget(ocp, k, reachable);
  const nlohmann::json params = {{"reg_min", 1e-15}, {"reg_init", 1e-15}};
  Trajectory t = test::gravityGuess(ocp);
  DdpSolver ddp;
  ddp.setParameters(params);
  ASSERT_EQ(ddp.solve(ocp, t, toTolerance(1e-12, 100)).status, SolveStatus::Converged);
  const Mat sensitivity = solutionSensitivity(ocp, t, params, 1e-4);
  EXPECT_LT(test::relativeError(ddp.feedbackGains()[0], sensitivity), 1e-6);  // measured 8e-11
}

TEST(Ddp, FeedbackGainApproximatesTheSensitivityOnThePaperProblem) {
  // At the paper's solution the tracking residual is several cm, and Gauss-Newton
  // drops its curvature (and the costates' f_xx term) from the Riccati
  // recursion: K_0 is then the sensitivity of the Gauss-Newton model, measured
  // 1.8% from the true one (independent of eps, so not a difference error),
  // with every column within 1.5 degrees of the true direction.
  Ocp ocp = test::paperOcp();
  Trajectory t = test::gravityGuess(ocp);
  DdpSolver ddp;
  ASSERT_EQ(ddp.solve(ocp, t, toTolerance(1e-12, 100)).status, SolveStatus::Converged);
  const Mat& K0 = ddp.feedbackGains()[0];
  const Mat sensitivity = solutionSensitivity(ocp, t, nlohmann::json::object(), 1e-4);
  EXPECT_LT(test::relativeError(K0, sensitivity), 0.05);
  for (int i = 0; i < ocp.nx(); ++i)
    EXPECT_GT(K0.col(i).dot(sensitivity.col(i)) / (K0.col(i).norm() * sensitivity.col(i).norm()),
              0.995)
        << "column " << i;
}

TEST(Ddp, AbsurdProblemsNeverReturnNonFiniteTrajectories) {
  struct Case {
    const char* what;
    double velocity, target_distance, torque;
    SolveStatus ends;
  };
  // Each ends differently: no positive definite Quu at any reg (Failed),
  // derivatives that overflow (Diverged), a cost that overflows (Diverged),
  // a far target (line searches that barely progress: the budget ends it),
  // a target so far that no step is accepted at any reg (Failed).
  const Case cases[] = {
      {"v0 = 1e2 rad/s", 1e2, 0, 0, SolveStatus::Failed},
      {"v0 = 1e4 rad/s", 1e4, 0, 0, SolveStatus::Diverged},
      {"v0 = 1e6 rad/s", 1e6, 0, 0, SolveStatus::Diverged},
      {"target 1e6 m away", 0, 1e6, 0, SolveStatus::MaxIterations},
      {"target 1e100 m away", 0, 1e100, 0, SolveStatus::Failed},
      {"u = 1e6 Nm", 0, 0, 1e6, SolveStatus::Diverged},
  };
  for (const Case& c : cases) {
    Ocp ocp = test::paperOcp();
    Vec x0 = ocp.initialState();
    x0.tail(ocp.nu()).array() += c.velocity;
    ocp.setInitialState(x0);
    if (c.target_distance > 0)
      for (int k = 0; k <= ocp.horizon(); ++k)
        test::setTarget(ocp, k, Eigen::Vector3d::Constant(c.target_distance));
    Trajectory t = c.torque > 0 ? Trajectory::constant(ocp, Vec::Constant(ocp.nu(), c.torque))
                                : test::gravityGuess(ocp);
    DdpSolver ddp;
    ddp.setParameters({{"reg_init", 1e-9}});
    const SolveResult r = ddp.solve(ocp, t, toTolerance(1e-8, 50));
    // The status names how the solve ended: a solver that calls overflowing
    // derivatives a failure, or that stops flagging a hopeless
    // regularisation and spins to its budget, fails here.
    EXPECT_EQ(toString(r.status), std::string(toString(c.ends))) << c.what;
    EXPECT_TRUE(test::finite(t)) << c.what;
    if (std::isfinite(r.initial_cost)) {
      EXPECT_TRUE(std::isfinite(r.cost)) << c.what;
      EXPECT_LE(r.cost, r.initial_cost) << c.what;
    } else {
      EXPECT_EQ(r.status, SolveStatus::Diverged) << c.what;
    }
    expectFeasible(ocp, t);
  }
}

TEST(Ddp, WarmStartWhoseRolloutIsNotFiniteIsDivergedWithControlsUnchanged) {
  Ocp ocp = test::paperOcp();
  Trajectory t = Trajectory::constant(ocp, Vec::Constant(ocp.nu(), 1e100));
  const std::vector<Vec> guess = t.us;
  DdpSolver ddp;
  const SolveResult r = ddp.solve(ocp, t, toTolerance(1e-8, 30));
  EXPECT_EQ(r.status, SolveStatus::Diverged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(t.us, guess);
}

TEST(Ddp, RegularisationCarriesOverUntilReset) {
  Ocp unreachable = test::paperOcp();
  for (int k = 0; k <= unreachable.horizon(); ++k)
    test::setTarget(unreachable, k, Eigen::Vector3d(1e100, 0, 0));
  Ocp ocp = test::paperOcp();
  DdpSolver ddp;
  Trajectory t = test::gravityGuess(unreachable);
  ASSERT_EQ(ddp.solve(unreachable, t, toTolerance(0, 100)).status, SolveStatus::Failed);

  // Starting from reg_max, each accepted step only divides reg by 10.
  Trajectory carried = test::gravityGuess(ocp);
  const int with_large_reg = ddp.solve(ocp, carried, toTolerance(1e-8, 100)).iterations;
  ddp.solve(unreachable, t, toTolerance(0, 100));
  ddp.reset();
  Trajectory after_reset = test::gravityGuess(ocp);
  const int after_reset_iterations = ddp.solve(ocp, after_reset, toTolerance(1e-8, 100)).iterations;
  DdpSolver fresh;
  Trajectory from_fresh = test::gravityGuess(ocp);
  EXPECT_EQ(after_reset_iterations,
            fresh.solve(ocp, from_fresh, toTolerance(1e-8, 100)).iterations);
  EXPECT_GT(with_large_reg, after_reset_iterations);
}

TEST(Ddp, ReturnedStatesIgnoreTheWarmStartStates) {
  Ocp ocp = test::paperOcp();
  Trajectory t = test::gravityGuess(ocp);
  for (Vec& x : t.xs) x.setConstant(123.0);
  t.xs.resize(2);
  DdpSolver ddp;
  Budget b;
  b.iterations = 2;
  ddp.solve(ocp, t, b);
  expectFeasible(ocp, t);
}

TEST(Ddp, WrongControlCountIsRejected) {
  Ocp ocp = test::paperOcp();
  Trajectory t = test::gravityGuess(ocp);
  t.us.pop_back();
  DdpSolver ddp;
  EXPECT_THROW(ddp.solve(ocp, t, Budget{}), std::invalid_argument);
}

void expectRejectedNaming(const nlohmann::json& params, const std::string& key) {
  DdpSolver ddp;
  const nlohmann::json before = ddp.parameters();
  try {
    ddp.setParameters(params);
    ADD_FAILURE() << params.dump() << " was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("solver.params." + key), std::string::npos) << e.what();
  }
  EXPECT_EQ(ddp.parameters(), before) << "a rejected setting changed the solver";
}

TEST(Ddp, BadParametersNameTheKey) {
  expectRejectedNaming({{"reg_inti", 1e-6}}, "reg_inti");
  expectRejectedNaming({{"use_feedback", true}}, "use_feedback");
  expectRejectedNaming({{"reg_factor", 0.5}}, "reg_factor");
  expectRejectedNaming({{"th_accept", 2.0}}, "th_accept");
  expectRejectedNaming({{"alpha_min", 0.0}}, "alpha_min");
  expectRejectedNaming({{"reg_min", 0.0}}, "reg_min");
  expectRejectedNaming({{"reg_min", 1e-3}, {"reg_init", 1e-6}}, "reg_init");
  expectRejectedNaming({{"reg_min", 1e-3}, {"reg_max", 1e-6}}, "reg_max");
  expectRejectedNaming({{"th_grad", "small"}}, "th_grad");
}

TEST(Ddp, RegistryResolvesTheParameters) {
  auto solver = makeSolver("ddp", {{"reg_init", 1e-6}, {"th_accept", 0.2}});
  EXPECT_EQ(solver->name(), "ddp");
  const nlohmann::json p = solver->parameters();
  EXPECT_EQ(p.at("reg_init"), 1e-6);
  EXPECT_EQ(p.at("th_accept"), 0.2);
  EXPECT_EQ(p.at("reg_min"), 1e-9);
  EXPECT_EQ(p.at("reg_max"), 1e9);
  EXPECT_EQ(p.at("reg_factor"), 10.0);
  EXPECT_EQ(p.at("alpha_min"), 1.0 / 512);
  EXPECT_EQ(p.at("th_grad"), 1e-12);
  // A floor above the default initial regularisation or ceiling lifts them.
  EXPECT_EQ(makeSolver("ddp", {{"reg_min", 1e-3}})->parameters().at("reg_init"), 1e-3);
  const nlohmann::json high = makeSolver("ddp", {{"reg_min", 1e12}})->parameters();
  EXPECT_EQ(high.at("reg_init"), 1e12);
  EXPECT_EQ(high.at("reg_max"), 1e12);
}

}  // namespace
}  // namespace mpc
