#include <gtest/gtest.h>

#include <cmath>

#include "harness/loop/closed_loop.h"
#include "harness_support.h"

namespace mpc {
namespace {

using test::kDisturbance;
using test::runAssembled;
using test::shortCircle;

// What differs between two runs of one config by timing alone (configs/README.md).
nlohmann::json withoutTiming(nlohmann::json m) {
  for (const char* key :
       {"solve_time_us", "time_per_iteration", "per_iteration_fit", "deadline_misses",
        "wall_time_s", "build"})
    m.erase(key);
  m["warmup"].erase("elapsed_us");
  m["budget"].erase("calibration");
  return m;
}

TEST(ClosedLoop, IterationBudgetRunsAreDeterministic) {
  const Config config = shortCircle(2.3);
  const RunResult a = runAssembled(config), b = runAssembled(config);
  ASSERT_EQ(a.metrics["status"], "ok");
  EXPECT_EQ(a.metrics["cycles"], 2300);
  EXPECT_EQ(withoutTiming(a.metrics).dump(), withoutTiming(b.metrics).dump());
  ASSERT_EQ(a.cycles.size(), b.cycles.size());
  for (size_t i = 0; i < a.cycles.size(); ++i) {
    ASSERT_EQ(a.cycles[i].ee_m, b.cycles[i].ee_m) << "cycle " << i;
    ASSERT_EQ(a.cycles[i].cost.total(), b.cycles[i].cost.total()) << "cycle " << i;
  }
}

// Measured on the default 17 s circle (scored 2..17 s): AGD 8 it/cycle
// 75.7 mm rms, DDP 2 it/cycle 73.7 mm, DDP 10 it/cycle 73.7 mm: the error is
// the OCP's own trade-off between tracking and the state regularisation
// towards q0 (whose end-effector is 126 mm from the circle's start), not
// solver error. On this 3.5 s run (scored 2..3.5 s) AGD gives 69.5 mm and
// DDP 67.5 mm, while an arm that ignores the target (tracking weight 0)
// gives 223 mm. 80 mm leaves ~15 % for machine and library differences and
// fails any controller that does not follow the circle.
const double kTrackingRmsBound_mm = 80;

TEST(ClosedLoop, AgdWithEightIterationsTracksTheCircle) {
  const RunResult run = runAssembled(shortCircle(3.5));
  ASSERT_EQ(run.metrics["status"], "ok");
  EXPECT_EQ(run.metrics["iterations_per_cycle"]["min"], 8);
  EXPECT_LT(run.metrics["tracking_error_mm"]["rms"].get<double>(), kTrackingRmsBound_mm);
}

TEST(ClosedLoop, DdpWithTwoIterationsTracksTheCircle) {
  const RunResult run =
      runAssembled(shortCircle(3.5, {"solver.name=ddp", "solver.budget.iterations=2"}));
  ASSERT_EQ(run.metrics["status"], "ok");
  EXPECT_EQ(run.metrics["iterations_per_cycle"]["max"], 2);
  EXPECT_LT(run.metrics["tracking_error_mm"]["rms"].get<double>(), kTrackingRmsBound_mm);
}

TEST(ClosedLoop, SolverDivergenceEndsTheRunAsDiverged) {
  // A step of 1e30 N m overflows the rollout on the first iteration (the
  // warm-up is skipped: it would diverge first).
  const RunResult run =
      runAssembled(shortCircle(2.1, {"solver.params.alpha=1e30", "solver.warmup_iterations=0"}));
  EXPECT_EQ(run.metrics["status"], "diverged");
  EXPECT_EQ(run.metrics["diverged_at_cycle"], 0);
  EXPECT_EQ(run.metrics["cycles"], 0);
  EXPECT_TRUE(run.metrics["tracking_error_mm"]["rms"].is_null());
  EXPECT_EQ(nlohmann::json::parse(run.metrics.dump()), run.metrics);
}

TEST(ClosedLoop, PlantDivergenceMidRunEndsTheRunThere) {
  // 1e12 N on a 1.2 kg link: MuJoCo flags the acceleration and resets the
  // state, which the run must report rather than track on from q = 0.
  const RunResult run = runAssembled(
      loadConfig(kDisturbance, {"duration_s=2.5", "task.score_from_s=0",
                                "disturbance.pushes=[{\"start_s\": 1.0, \"duration_s\": 0.1, "
                                "\"force_n\": [1e12, 0, 0]}]"}));
  EXPECT_EQ(run.metrics["status"], "diverged");
  EXPECT_EQ(run.metrics["diverged_at_cycle"], 1000);
  EXPECT_EQ(run.metrics["cycles"], 1001);
  EXPECT_TRUE(run.metrics["tracking_error_mm"]["rms"].is_number());
}

TEST(ClosedLoop, OneMicrosecondWallClockBudgetMissesEveryCycle) {
  const RunResult run = runAssembled(shortCircle(
      0.3, {"task.score_from_s=0", "solver.budget.mode=wall_clock", "solver.budget.wall_us=1"}));
  ASSERT_EQ(run.metrics["status"], "ok");
  EXPECT_EQ(run.metrics["cycles"], 300);
  EXPECT_EQ(run.metrics["deadline_misses"], 300);
  EXPECT_EQ(run.metrics["budget"]["deadline_us"], 1.0);
  // The first iteration always runs; the budget stops every later one.
  EXPECT_EQ(run.metrics["iterations_per_cycle"]["max"], 1);
}

TEST(ClosedLoop, FeedbackActsOnLateSolutionsOnly) {
  // The circle from t = 0, so that the arm moves and x - x0 can be non-zero.
  const std::vector<std::string> ddp = {"task.start_s=0", "task.score_from_s=0", "solver.name=ddp",
                                        "solver.budget.iterations=2"};
  auto run = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), ddp.begin(), ddp.end());
    return runAssembled(shortCircle(0.3, extra));
  };
  // On time, x0 of the solution is the measured state: the term is zero.
  const RunResult on_time = run({}), on_time_fb = run({"solver.feedback=true"});
  EXPECT_TRUE(on_time_fb.metrics["feedback_used"].get<bool>());
  EXPECT_FALSE(on_time.metrics["feedback_used"].get<bool>());
  EXPECT_EQ(on_time.cycles.back().ee_m, on_time_fb.cycles.back().ee_m);
  // Every cycle late: the previous solution meets a newer state.
  const std::vector<std::string> late = {"solver.budget.mode=wall_clock",
                                         "solver.budget.wall_us=1"};
  std::vector<std::string> late_fb = late;
  late_fb.push_back("solver.feedback=true");
  EXPECT_NE(run(late).cycles.back().ee_m, run(late_fb).cycles.back().ee_m);
}

// The rms distance (mm) between two runs' end-effectors over cycles [from, to).
double rmsApart_mm(const RunResult& a, const RunResult& b, size_t from, size_t to) {
  double squared = 0;
  for (size_t i = from; i < to; ++i)
    squared += (a.cycles.at(i).ee_m - b.cycles.at(i).ee_m).squaredNorm();
  return 1000 * std::sqrt(squared / (to - from));
}

TEST(ClosedLoop, FeedbackOnALateSolutionActsAsTheOnTimeSolveWould) {
  // Every solve late (1 us: one DDP iteration, delivered a cycle later), the
  // plant gets u0 + K0 (x - x0) from the solution at the previous state x0.
  // K0 = du0*/dx0 (tests/ddp_test.cpp), so to first order that is the torque
  // of the on-time solve at x, and a push makes x - x0 large. Over the push
  // and the 0.3 s after it, measured rms distances to the on-time run: 0.005
  // mm with feedback, 0.31 mm without, 0.61 mm with the sign of K0 (x - x0)
  // flipped, the bug this catches (the test above sees any change).
  auto run = [](std::vector<std::string> extra) {
    extra.insert(extra.begin(),
                 {"duration_s=1", "task.score_from_s=0", "solver.name=ddp",
                  "disturbance.pushes=[{\"start_s\": 0.5, \"duration_s\": 0.2, "
                  "\"force_n\": [0, 30, 0]}]"});
    return runAssembled(loadConfig(kDisturbance, extra));
  };
  const RunResult on_time = run({"solver.budget.iterations=1"});
  const RunResult late = run({"solver.budget.mode=wall_clock", "solver.budget.wall_us=1"});
  const RunResult late_fb = run(
      {"solver.budget.mode=wall_clock", "solver.budget.wall_us=1", "solver.feedback=true"});
  for (const RunResult* r : {&on_time, &late, &late_fb}) ASSERT_EQ(r->metrics["status"], "ok");
  const double without = rmsApart_mm(late, on_time, 500, 1000);
  const double with = rmsApart_mm(late_fb, on_time, 500, 1000);
  EXPECT_GT(without, 0.1) << "the push must make a late solution matter";
  EXPECT_LT(with, 0.1 * without) << "with feedback " << with << " mm, without " << without;
}

TEST(ClosedLoop, EqualComputeRunsItsCalibratedCountAsAFixedCountUntilItsFirstLateSolve) {
  const RunResult equal =
      runAssembled(shortCircle(0.3, {"task.score_from_s=0", "solver.budget.mode=equal_compute",
                                      "solver.budget.wall_us=300"}));
  ASSERT_EQ(equal.metrics["status"], "ok");
  const nlohmann::json& calibration = equal.metrics["budget"]["calibration"];
  const int count = calibration["iterations"];
  EXPECT_GE(count, 1);
  EXPECT_GT(calibration["per_iteration_us"].get<double>(), 0);
  EXPECT_EQ(equal.metrics["budget"]["iterations"], count);
  EXPECT_EQ(equal.metrics["iterations_per_cycle"]["min"], count);
  EXPECT_EQ(equal.metrics["iterations_per_cycle"]["max"], count);

  // A late solve's solution reaches the plant a cycle late, so the runs part
  // after the first miss (which cycle that is depends on the machine).
  const RunResult fixed = runAssembled(shortCircle(
      0.3, {"task.score_from_s=0", "solver.budget.iterations=" + std::to_string(count)}));
  ASSERT_EQ(equal.cycles.size(), fixed.cycles.size());
  size_t i = 0;
  for (; i < equal.cycles.size(); ++i) {
    ASSERT_EQ(equal.cycles[i].ee_m, fixed.cycles[i].ee_m) << "cycle " << i;
    if (equal.cycles[i].deadline_miss) break;
  }
  if (i == equal.cycles.size()) {
    for (const char* key : {"tracking_error_mm", "running_cost", "cycles"})
      EXPECT_EQ(equal.metrics[key], fixed.metrics[key]) << key;
  }
}

TEST(ClosedLoop, EqualComputeDeliversALateSolveACycleLateAsWallClockDoes) {
  // 1 us: the count is 1 and every solve is late, as with a 1 us wall-clock
  // budget, whose solves stop after their first iteration.
  auto run = [](const std::string& mode) {
    return runAssembled(shortCircle(0.3, {"task.score_from_s=0", "solver.budget.mode=" + mode,
                                           "solver.budget.wall_us=1"}));
  };
  const RunResult equal = run("equal_compute"), wall_clock = run("wall_clock");
  const RunResult on_time = runAssembled(
      shortCircle(0.3, {"task.score_from_s=0", "solver.budget.iterations=1"}));
  ASSERT_EQ(equal.metrics["budget"]["iterations"], 1);
  EXPECT_EQ(equal.metrics["deadline_misses"], 300);
  EXPECT_EQ(wall_clock.metrics["deadline_misses"], 300);
  EXPECT_EQ(equal.cycles.back().ee_m, wall_clock.cycles.back().ee_m);
  EXPECT_NE(equal.cycles.back().ee_m, on_time.cycles.back().ee_m);
}

TEST(ClosedLoop, EqualComputeCalibratesOnAPilotsProblemsAroundTheTaskStart) {
  // Starts at 2 s: the pilot runs to 2.5 s and is sampled over its last 2 s.
  const RunResult run =
      runAssembled(shortCircle(2.5, {"solver.budget.mode=equal_compute",
                                      "solver.budget.wall_us=300"}));
  ASSERT_EQ(run.metrics["status"], "ok");
  const nlohmann::json& c = run.metrics["budget"]["calibration"];
  EXPECT_EQ(c["pilot"]["duration_s"], 2.5);
  EXPECT_EQ(c["pilot"]["iterations"], c["large_iterations"]);
  EXPECT_EQ(c["problems"], 100);
  EXPECT_EQ(c["small_us"].size(), 100);
  EXPECT_EQ(c["large_us"].size(), 100);
  EXPECT_DOUBLE_EQ(c["t_s"].front().get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(c["t_s"].back().get<double>(), 2.48);
  EXPECT_EQ(c["quantile"], 0.99);
  EXPECT_EQ(c["headroom"], 0.1);
  const int count = c["iterations"];
  EXPECT_DOUBLE_EQ(c["predicted_us"].get<double>(),
                   c["intercept_us"].get<double>() + count * c["per_iteration_us"].get<double>());
  // The p99 fills at most 90 % of the budget, and one more iteration would overfill it.
  if (count > 1) {
    EXPECT_LE(c["predicted_us"].get<double>(), 0.9 * 300);
  }
  EXPECT_GT(c["intercept_us"].get<double>() + (count + 1) * c["per_iteration_us"].get<double>(),
            0.9 * 300);
}

TEST(ClosedLoop, EveryRunFitsItsPerIterationCostOnItsOwnProblemsAfterTheRun) {
  const RunResult run = runAssembled(shortCircle(0.3, {"task.score_from_s=0"}));
  const nlohmann::json& fit = run.metrics["per_iteration_fit"];
  EXPECT_EQ(fit["from"], "post_run");
  EXPECT_EQ(fit["quantile"], 0.5);
  EXPECT_EQ(fit["problems"], 100);
  EXPECT_DOUBLE_EQ(fit["t_s"].at(1).get<double>(), 0.003);
  EXPECT_TRUE(fit["per_iteration_us"].is_number());
  EXPECT_TRUE(fit["intercept_us"].is_number());

  // The solver diverges on cycle 0's problem, the only one the run reached:
  // no problem is timed and the fit is null, with the reason.
  const RunResult diverged =
      runAssembled(shortCircle(2.1, {"solver.params.alpha=1e30", "solver.warmup_iterations=0"}));
  const nlohmann::json& none = diverged.metrics["per_iteration_fit"];
  EXPECT_EQ(none["problems"], 0);
  EXPECT_EQ(none["skipped"], 1);
  EXPECT_EQ(none["skipped_reason"].get<std::string>().rfind("diverged after", 0), 0);
  EXPECT_TRUE(none["per_iteration_us"].is_null());
}

TEST(ClosedLoop, PushResponsesAreMeasuredAgainstTheUndisturbedRun) {
  const RunResult run = runAssembled(
      loadConfig(kDisturbance, {"duration_s=3", "task.score_from_s=0",
                                "disturbance.pushes=[{\"start_s\": 0.5, \"duration_s\": 0.5, "
                                "\"force_n\": [0, 30, 0]}]"}));
  ASSERT_EQ(run.metrics["status"], "ok");
  const nlohmann::json& push = run.metrics["pushes"].at(0);
  // Deterministic runs coincide exactly until the push starts.
  EXPECT_EQ(push["deviation_before_mm"], 0.0);
  EXPECT_EQ(push["recovery_threshold_mm"], 10.0);
  // 30 N sideways moves a compliant arm by centimetres; it recovers after.
  EXPECT_GT(push["peak_deviation_mm"].get<double>(), 20);
  EXPECT_TRUE(push["recovered"].get<bool>());
  EXPECT_GT(push["recovery_time_s"].get<double>(), 0);
  EXPECT_LT(push["recovery_time_s"].get<double>(), 2);
  const size_t at_push = 600;  // t = 0.6 s
  EXPECT_EQ(run.cycles[at_push].force_n, Eigen::Vector3d(0, 30, 0));
  EXPECT_EQ(run.cycles[at_push + 500].force_n, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace mpc
