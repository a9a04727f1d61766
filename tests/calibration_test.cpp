#include "harness/loop/calibration.h"

#include <gtest/gtest.h>

#include "harness/loop/scenario.h"
#include "harness_support.h"

namespace mpc {
namespace {

using test::shortCircle;

// Synthetic timings: one solve per problem, problem i taking a + b_i k us at
// k iterations with b_i = b + step i, so the quantiles are known exactly.
ProblemTimings linearTimings(int problems, double a, double b, double step) {
  ProblemTimings t;
  t.repeats = 1;
  for (int i = 0; i < problems; ++i) {
    const double slope = b + step * i;
    t.t_s.push_back(i * 1e-3);
    t.small_us.push_back({a + slope * t.small_iterations});
    t.large_us.push_back({a + slope * t.large_iterations});
  }
  return t;
}

TEST(Calibration, EvenlySpacedSamplesStartAtTheRangesStartAndTakeAllOfAShortRange) {
  const std::vector<size_t> spaced = evenlySpaced(1500, 3500, 100);
  ASSERT_EQ(spaced.size(), 100u);
  EXPECT_EQ(spaced.front(), 1500u);
  EXPECT_EQ(spaced[1], 1520u);
  EXPECT_EQ(spaced.back(), 3480u);
  EXPECT_EQ(evenlySpaced(0, 50, 100).size(), 50u);
  EXPECT_EQ(evenlySpaced(0, 50, 100).back(), 49u);
  EXPECT_TRUE(evenlySpaced(5, 5, 10).empty());
}

TEST(Calibration, TheLineGoesThroughTheQuantileOfEachCount) {
  // 100 problems, slopes 8.00 .. 8.99 us: the nearest-rank p99 is the 99th
  // (8.98), the median the 50th (8.49); the intercept is 5 us for all.
  const ProblemTimings t = linearTimings(100, 5, 8, 0.01);
  const LineFit p99 = fitLine(t, 0.99), p50 = fitLine(t, 0.5);
  EXPECT_NEAR(p99.per_iteration_us, 8.98, 1e-9);
  EXPECT_NEAR(p99.intercept_us, 5, 1e-9);
  EXPECT_NEAR(p50.per_iteration_us, 8.49, 1e-9);
  EXPECT_EQ(p99.quantile, 0.99);
  EXPECT_THROW(fitLine(ProblemTimings{}, 0.5), std::runtime_error);
}

TEST(Calibration, TheCountIsTheLargestWhosePredictedTimeFitsTheBudget) {
  const LineFit fit{0.99, 5, 8.98};
  const int k = iterationsWithin(fit, 1000);
  EXPECT_EQ(k, 110);  // 5 + 8.98 * 110 = 992.8 us; 111 would take 1001.78 us
  EXPECT_LE(fit.intercept_us + fit.per_iteration_us * k, 1000);
  EXPECT_GT(fit.intercept_us + fit.per_iteration_us * (k + 1), 1000);
  // The first iteration always runs, even when it is predicted late.
  EXPECT_EQ(iterationsWithin(fit, 1), 1);
  EXPECT_THROW(iterationsWithin(LineFit{0.99, 5, 0}, 1000), std::runtime_error);
}

TEST(Calibration, OneSlowSolveInAHundredDoesNotMoveTheP99CountButTwoDo) {
  ProblemTimings t = linearTimings(100, 5, 8, 0);
  const int quiet = iterationsWithin(fitLine(t, kCalibrationQuantile), 1000);
  EXPECT_EQ(quiet, 124);  // (1000 - 5) / 8
  t.small_us[10] = t.large_us[10] = {5000};  // preempted
  EXPECT_EQ(iterationsWithin(fitLine(t, kCalibrationQuantile), 1000), quiet);
  t.small_us[20] = {5 + 16};  // twice the cost per iteration
  t.large_us[20] = {5 + 16 * 20};
  EXPECT_LT(iterationsWithin(fitLine(t, kCalibrationQuantile), 1000), quiet);
}

TEST(Calibration, TheQuantileIsOverProblemMediansSoPreemptedRepeatsDoNotSetTheCount) {
  // 20 problems of 5 repeats, each problem's median at 5 + 8 k us.
  ProblemTimings t;
  for (int i = 0; i < 20; ++i) {
    t.t_s.push_back(i * 1e-3);
    t.small_us.push_back(std::vector<double>(5, 13));
    t.large_us.push_back(std::vector<double>(5, 165));
  }
  // A busy phase: two repeats of every problem preempted for 4 ms.
  for (int i = 0; i < 20; ++i)
    for (int r : {1, 3}) {
      t.small_us[i][r] += 4000;
      t.large_us[i][r] += 4000;
    }
  const LineFit fit = fitLine(t, kCalibrationQuantile);
  EXPECT_NEAR(fit.per_iteration_us, 8, 1e-12);
  EXPECT_NEAR(fit.intercept_us, 5, 1e-12);
  // A problem that is slow in most of its repeats is a slow problem.
  t.small_us[7] = {21, 21, 21, 13, 21};
  t.large_us[7] = {325, 325, 325, 165, 325};
  EXPECT_NEAR(fitLine(t, kCalibrationQuantile).per_iteration_us, 16, 1e-12);
}

// The paper's problem at the circle's start, tracking active.
std::vector<SampledProblem> problemsAtTheStart(const Config& c, const Assembly& a, int count) {
  Ocp ocp(a.dynamics, c.ocp);
  Vec x0 = Vec::Zero(ocp.nx());
  x0.head(ocp.nu()) = c.initial_q;
  ocp.setInitialState(x0);
  const auto data = ocp.createData();
  const Trajectory guess = Trajectory::constant(ocp, ocp.gravity(*data, c.initial_q));
  return std::vector<SampledProblem>(count, {c.task.start_s, x0, guess});
}

TEST(Calibration, EveryProblemIsTimedAtBothCountsWithItsRepeats) {
  const Config c = shortCircle(3);
  const Assembly a = assemble(c);
  const ProblemTimings t = timeProblems(c, a, c.solver, problemsAtTheStart(c, a, 3));
  EXPECT_EQ(t.t_s, std::vector<double>(3, 2.0));
  ASSERT_EQ(t.small_us.size(), 3u);
  ASSERT_EQ(t.large_us.size(), 3u);
  EXPECT_EQ(t.repeats, kTimingRepeats);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(t.small_us[i].size(), static_cast<size_t>(kTimingRepeats));
    EXPECT_EQ(t.large_us[i].size(), static_cast<size_t>(kTimingRepeats));
  }
  EXPECT_EQ(t.skipped, 0);
}

TEST(Calibration, ASolverThatDivergesOnEveryProblemIsACalibrationDivergence) {
  const Config c = shortCircle(3, {"solver.params.alpha=1e30", "solver.budget.mode=equal_compute"});
  const Assembly a = assemble(c);
  const std::vector<SampledProblem> problems = problemsAtTheStart(c, a, 2);
  const ProblemTimings t = timeProblems(c, a, c.solver, problems);
  EXPECT_TRUE(t.t_s.empty());
  EXPECT_EQ(t.skipped, 2);
  EXPECT_TRUE(t.skipped_diverged);
  // The first timed solve names the problem (the iterations it completed are the solver's).
  EXPECT_EQ(t.skipped_reason.rfind("diverged after ", 0), 0u) << t.skipped_reason;
  EXPECT_NE(t.skipped_reason.find(" of 1 iterations at t = 2 s"), std::string::npos)
      << t.skipped_reason;
  EXPECT_THROW(calibrateIterations(c, a, c.solver, problems), CalibrationDiverged);
}

}  // namespace
}  // namespace mpc
