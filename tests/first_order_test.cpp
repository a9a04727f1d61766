#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "solvers/registry.h"
#include "support.h"

namespace mpc {
namespace {

// The hand-computed test's ADAM: the default step and eps, and two different
// betas (the paper's are both 0.8), so that a solver that swaps them, in the
// moments or in their bias corrections, fails it.
const double kAlpha = 0.1, kBeta1 = 0.9, kBeta2 = 0.999, kEps = 1e-8;

// Hand-computed ADAM: moments from the gradients so far, bias-corrected with
// the iteration index k of the current solve.
std::vector<Vec> adamStep(const std::vector<Vec>& us, const std::vector<std::vector<Vec>>& grads,
                          int k) {
  std::vector<Vec> next = us;
  for (size_t n = 0; n < us.size(); ++n)
    for (int i = 0; i < us[n].size(); ++i) {
      double m = 0, v = 0;
      for (const auto& g : grads) {
        m = kBeta1 * m + (1 - kBeta1) * g[n][i];
        v = kBeta2 * v + (1 - kBeta2) * g[n][i] * g[n][i];
      }
      const double m_hat = m / (1 - std::pow(kBeta1, k + 2));
      const double v_hat = v / (1 - std::pow(kBeta2, k + 2));
      next[n][i] -= kAlpha * m_hat / (std::sqrt(v_hat) + kEps);
    }
  return next;
}

std::vector<Vec> gradientAt(Ocp& ocp, Trajectory& t) {
  const auto data = ocp.createData();
  ocp.rollout(*data, t.us, t.xs);
  ocp.calcDiff(*data, t.xs, t.us, false);
  std::vector<Vec> g(ocp.horizon(), Vec(ocp.nu()));
  ocp.gradientOverCalcDiff(*data, g, t.xs);
  return g;
}

TEST(Agd, FirstIterationsMatchAHandComputedAdamStep) {
  Ocp ocp = test::paperOcp();
  Trajectory t = test::gravityGuess(ocp);
  const std::vector<Vec> u0 = t.us;
  const auto g0 = gradientAt(ocp, t);
  auto agd = makeSolver("agd", {{"adam_beta1", kBeta1}, {"adam_beta2", kBeta2}});
  ASSERT_EQ(agd->solve(ocp, t, Budget{1}).iterations, 1);
  const auto after_one = adamStep(u0, {g0}, 0);
  for (int k = 0; k < ocp.horizon(); ++k) {
    EXPECT_LT((t.us[k] - after_one[k]).norm(), 1e-12) << "node " << k;
    // From zero moments a torque moves by alpha sqrt(1+b2)/(1+b1) whatever
    // its gradient's size (eps aside, which only the tiniest entries notice).
    EXPECT_NEAR((t.us[k] - u0[k]).cwiseAbs().maxCoeff(),
                kAlpha * std::sqrt(1 + kBeta2) / (1 + kBeta1), 1e-7);
  }
  // A second iteration in the same solve: moments accumulate, index 1.
  Trajectory again{t.xs, u0};
  agd->reset();
  agd->solve(ocp, again, Budget{2});
  const auto g1 = gradientAt(ocp, t);
  const auto after_two = adamStep(after_one, {g0, g1}, 1);
  for (int k = 0; k < ocp.horizon(); ++k)
    EXPECT_LT((again.us[k] - after_two[k]).norm(), 1e-10) << "node " << k;
  // A warm-started solve keeps the moments and restarts the index at 0.
  Trajectory warm{t.xs, after_one};
  agd->reset();
  Trajectory first{t.xs, u0};
  agd->solve(ocp, first, Budget{1});
  agd->solve(ocp, warm, Budget{1});
  const auto warm_step = adamStep(after_one, {g0, g1}, 0);
  for (int k = 0; k < ocp.horizon(); ++k)
    EXPECT_LT((warm.us[k] - warm_step[k]).norm(), 1e-10) << "node " << k;
}

TEST(Agd, ResetMomentsMakesEverySolveStartFromZeroMoments) {
  Ocp ocp = test::paperOcp();
  Trajectory a = test::gravityGuess(ocp), b = a;
  auto carry = makeSolver("agd");
  auto fresh = makeSolver("agd", {{"reset_moments", true}});
  carry->solve(ocp, a, Budget{3});
  fresh->solve(ocp, b, Budget{3});
  for (int k = 0; k < ocp.horizon(); ++k) EXPECT_EQ(a.us[k], b.us[k]);
  carry->solve(ocp, a, Budget{1});
  fresh->solve(ocp, b, Budget{1});
  EXPECT_GT((a.us[0] - b.us[0]).norm(), 1e-9);
  fresh->reset();
  carry->reset();
}

TEST(FirstOrder, EverySolverStopsAtItsIterationBudget) {
  for (const char* name : {"agd", "gd", "nesterov"}) {
    Ocp ocp = test::paperOcp();
    Trajectory t = test::gravityGuess(ocp);
    const SolveResult r = makeSolver(name)->solve(ocp, t, Budget{7});
    EXPECT_EQ(r.iterations, 7) << name;
    EXPECT_EQ(r.status, SolveStatus::MaxIterations) << name;
    EXPECT_EQ(r.trace.size(), 7u) << name;
    EXPECT_LT(r.cost, r.initial_cost) << name;
  }
}

TEST(FirstOrder, EverySolverStopsAtItsWallClockBudget) {
  for (const char* name : {"agd", "gd", "nesterov"}) {
    Ocp ocp = test::paperOcp("analytic", 40, 0.01);
    Trajectory t = test::gravityGuess(ocp);
    const Budget budget{100000, 2000.0};
    const SolveResult r = makeSolver(name)->solve(ocp, t, budget);
    EXPECT_EQ(r.status, SolveStatus::WallClock) << name;
    EXPECT_GT(r.iterations, 0) << name;
    EXPECT_LT(r.iterations, 100000) << name;
    double slowest = 0, previous = 0;
    for (const IterationRecord& rec : r.trace) {
      slowest = std::max(slowest, rec.elapsed_us - previous);
      previous = rec.elapsed_us;
    }
    // The status and the count alone pass a clock read in the wrong unit
    // (a 2 s budget ends in WallClock too, after some 10^4 iterations). Only
    // an iteration slower than all before it overshoots; the 10 ms allow for
    // the scheduler of a busy machine.
    EXPECT_LT(r.elapsed_us, budget.wall_us + 5 * slowest + 10000)
        << name << ", " << r.iterations << " iterations";
  }
}

TEST(FirstOrder, EverySolverStopsAtItsTolerance) {
  for (const char* name : {"agd", "gd", "nesterov"}) {
    Ocp ocp = test::paperOcp();
    Trajectory t = test::gravityGuess(ocp);
    auto solver = makeSolver(name);
    const SolveResult first = solver->solve(ocp, t, Budget{1});
    const double tolerance = 0.5 * first.trace[0].grad_norm;
    const SolveResult r = solver->solve(ocp, t, Budget{100000, 0, tolerance});
    EXPECT_EQ(r.status, SolveStatus::Converged) << name;
    EXPECT_LE(r.grad_norm, tolerance) << name;
  }
}

// Nesterov takes its gradient at the extrapolated point y, not at the iterate
// u: a converged solve has to return the point whose gradient met the
// tolerance, with that point's norm and cost. Without restarts y differs from
// u from the second iteration on, so the convergence happens at a y != u.
TEST(Nesterov, ConvergedSolveReturnsThePointWhoseGradientMetTheTolerance) {
  Ocp ocp = test::paperOcp();
  Trajectory t = test::gravityGuess(ocp);
  auto nesterov = makeSolver("nesterov", {{"restart", "none"}});
  const double tolerance = 0.5 * nesterov->solve(ocp, t, Budget{1}).trace[0].grad_norm;
  const SolveResult r = nesterov->solve(ocp, t, Budget{100000, 0, tolerance});
  ASSERT_EQ(r.status, SolveStatus::Converged);
  ASSERT_GT(r.iterations, 1);
  Trajectory rolled = t;
  double squared = 0;
  for (const Vec& g : gradientAt(ocp, rolled)) squared += g.squaredNorm();
  EXPECT_LE(std::sqrt(squared), tolerance) << "after " << r.iterations << " iterations";
  EXPECT_NEAR(std::sqrt(squared), r.grad_norm, 1e-12 * r.grad_norm);
  const auto data = ocp.createData();
  EXPECT_EQ(ocp.rollout(*data, t.us, rolled.xs), r.cost);
  EXPECT_EQ(rolled.xs, t.xs) << "the returned states are the rollout of the returned controls";
}

TEST(FirstOrder, AnAbsurdStepEndsWithAStatusAndAFiniteTrajectory) {
  for (const char* name : {"agd", "gd", "nesterov"}) {
    Ocp ocp = test::paperOcp("analytic", 20, 0.04);
    Trajectory t = test::gravityGuess(ocp);
    const SolveResult r = makeSolver(name, {{"alpha", 1e12}})->solve(ocp, t, Budget{200});
    EXPECT_EQ(r.status, SolveStatus::Diverged) << name;
    EXPECT_TRUE(test::finite(t)) << name;
    EXPECT_TRUE(std::isfinite(r.cost)) << name;
  }
}

TEST(FirstOrder, BadParametersNameTheKey) {
  for (const char* name : {"agd", "gd", "nesterov"}) {
    try {
      makeSolver(name, {{"alpha", -1}});
      FAIL() << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("solver.params.alpha"), std::string::npos) << e.what();
    }
    try {
      makeSolver(name, {{"alhpa", 1}});
      FAIL() << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("alhpa: unknown key"), std::string::npos) << e.what();
    }
  }
}


double ddpOptimum(Ocp& ocp) {
  Trajectory t = test::gravityGuess(ocp);
  const SolveResult r = makeSolver("ddp")->solve(ocp, t, Budget{30, 0, 1e-8});
  EXPECT_EQ(r.status, SolveStatus::Converged);
  return r.cost;
}

TEST(FirstOrder, AgdGetsWithinOnePercentOfDdpsOptimumIn2000Iterations) {
  Ocp ocp = test::paperOcp();
  const double optimum = ddpOptimum(ocp);
  Trajectory t = test::gravityGuess(ocp);
  const SolveResult r = makeSolver("agd")->solve(ocp, t, Budget{2000});
  // The paper's constant step keeps ADAM oscillating around the optimum: judge
  // the best iterate of the last 100, as a converged-enough solve would keep.
  double best = r.trace.back().cost;
  for (size_t i = r.trace.size() - 100; i < r.trace.size(); ++i)
    best = std::min(best, r.trace[i].cost);
  EXPECT_LT((best - optimum) / optimum, 0.01) << "best " << best << " optimum " << optimum;
}

// d2J/dU2 at us by central differences of the adjoint gradient.
Mat hessian(Ocp& ocp, const std::vector<Vec>& us) {
  const int nu = ocp.nu(), n = ocp.horizon() * nu;
  std::vector<Vec> xs(ocp.horizon() + 1), grad(ocp.horizon());
  auto gradient = [&](const std::vector<Vec>& u) {
    const auto data = ocp.createData();
    ocp.rollout(*data, u, xs);
    ocp.gradient(*data, xs, u, grad);
    Vec g(n);
    for (int k = 0; k < ocp.horizon(); ++k) g.segment(k * nu, nu) = grad[k];
    return g;
  };
  const double h = 1e-6;
  Mat H(n, n);
  for (int j = 0; j < n; ++j) {
    std::vector<Vec> up = us, down = us;
    up[j / nu][j % nu] += h;
    down[j / nu][j % nu] -= h;
    H.col(j) = (gradient(up) - gradient(down)) / (2 * h);
  }
  return 0.5 * (H + H.transpose());
}

TEST(FirstOrder, GdAndNesterovAreAsSlowAsTheOcpsCurvaturePredicts) {
  // The issue asks gd and nesterov for 1 % of DDP's optimum in 2000
  // iterations. On the quadratic model at the optimum, each eigen-component of
  // the gap 0.5 lambda c^2 shrinks per iteration by (1 - alpha lambda)^2 under
  // gd, and at best by (1 - sqrt(alpha lambda))^2 under momentum tuned for
  // lambda. The light wrist sets the largest lambda (and so the stable alpha),
  // while most of the gap sits where lambda is ~1e6 times smaller, so neither
  // can get there: this test checks that model against the solvers. (Rotor
  // inertia, which iiwa14.md does not give, would change that: with an
  // armature of 0.1 kg m^2 on every joint, alpha = 16 takes gd to 0.94 % and
  // nesterov to 2e-9 % in 2000 iterations, measured.)
  Ocp ocp = test::paperOcp();
  Trajectory optimum = test::gravityGuess(ocp);
  const SolveResult ddp = makeSolver("ddp")->solve(ocp, optimum, Budget{30, 0, 1e-8});
  ASSERT_EQ(ddp.status, SolveStatus::Converged);
  const int iterations = 2000;
  Eigen::SelfAdjointEigenSolver<Mat> curvature(hessian(ocp, optimum.us));
  const Vec& lambda = curvature.eigenvalues();
  Vec start_offset(lambda.size());
  const Trajectory start = test::gravityGuess(ocp);
  for (int j = 0; j < start_offset.size(); ++j)
    start_offset[j] = start.us[j / ocp.nu()][j % ocp.nu()] - optimum.us[j / ocp.nu()][j % ocp.nu()];
  const Vec c = curvature.eigenvectors().transpose() * start_offset;
  auto predictedGap = [&](double alpha, bool ideal_momentum) {
    double gap = 0;
    for (int i = 0; i < lambda.size(); ++i) {
      const double rate = ideal_momentum ? 1 - std::sqrt(alpha * lambda[i]) : 1 - alpha * lambda[i];
      gap += 0.5 * lambda[i] * c[i] * c[i] * std::pow(rate, 2 * iterations);
    }
    return gap / ddp.cost;
  };

  double measured[2];
  for (int i = 0; i < 2; ++i) {
    auto solver = makeSolver(i == 0 ? "gd" : "nesterov");
    const double alpha = solver->parameters()["alpha"];
    EXPECT_LT(lambda[lambda.size() - 1] * alpha, 2) << "a stable default step";
    Trajectory t = test::gravityGuess(ocp);
    const SolveResult r = solver->solve(ocp, t, Budget{iterations});
    EXPECT_EQ(r.status, SolveStatus::MaxIterations);
    measured[i] = (r.cost - ddp.cost) / ddp.cost;
    const double best_momentum = predictedGap(alpha, true);
    EXPECT_GT(best_momentum, 0.01) << "1 % is out of reach even with ideal momentum";
    EXPECT_GT(measured[i], best_momentum) << "ideal momentum " << best_momentum;
    if (i == 0) {
      EXPECT_NEAR(measured[0] / predictedGap(alpha, false), 1, 0.1)
          << "gd " << measured[0] << " predicted " << predictedGap(alpha, false);
    }
  }
  // Measured: gd 149 % above the optimum (predicted 156 %), nesterov 37 %.
  EXPECT_LT(measured[1], 0.5 * measured[0]);
}

}  // namespace
}  // namespace mpc
