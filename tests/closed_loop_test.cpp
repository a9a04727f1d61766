#include <gtest/gtest.h>

#include "harness/closed_loop.h"
#include "harness_support.h"

namespace mpc {
namespace {

using test::kDisturbance;
using test::shortCircle;

// What differs between two runs of one config by timing alone (configs/README.md).
nlohmann::json withoutTiming(nlohmann::json m) {
  for (const char* key :
       {"solve_time_us", "time_per_iteration", "deadline_misses", "wall_time_s", "build"})
    m.erase(key);
  m["warmup"].erase("elapsed_us");
  m["budget"].erase("calibration");
  return m;
}

TEST(ClosedLoop, IterationBudgetRunsAreDeterministic) {
  const Config config = shortCircle(2.3);
  const RunResult a = runClosedLoop(config), b = runClosedLoop(config);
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
  const RunResult run = runClosedLoop(shortCircle(3.5));
  ASSERT_EQ(run.metrics["status"], "ok");
  EXPECT_EQ(run.metrics["iterations_per_cycle"]["min"], 8);
  EXPECT_LT(run.metrics["tracking_error_mm"]["rms"].get<double>(), kTrackingRmsBound_mm);
}

TEST(ClosedLoop, DdpWithTwoIterationsTracksTheCircle) {
  const RunResult run =
      runClosedLoop(shortCircle(3.5, {"solver.name=ddp", "solver.budget.iterations=2"}));
  ASSERT_EQ(run.metrics["status"], "ok");
  EXPECT_EQ(run.metrics["iterations_per_cycle"]["max"], 2);
  EXPECT_LT(run.metrics["tracking_error_mm"]["rms"].get<double>(), kTrackingRmsBound_mm);
}

TEST(ClosedLoop, SolverDivergenceEndsTheRunAsDiverged) {
  // A step of 1e30 N m overflows the rollout on the first iteration (the
  // warm-up is skipped: it would diverge first).
  const RunResult run =
      runClosedLoop(shortCircle(2.1, {"solver.params.alpha=1e30", "solver.warmup_iterations=0"}));
  EXPECT_EQ(run.metrics["status"], "diverged");
  EXPECT_EQ(run.metrics["diverged_at_cycle"], 0);
  EXPECT_EQ(run.metrics["cycles"], 0);
  EXPECT_TRUE(run.metrics["tracking_error_mm"]["rms"].is_null());
  EXPECT_EQ(nlohmann::json::parse(run.metrics.dump()), run.metrics);
}

TEST(ClosedLoop, PlantDivergenceMidRunEndsTheRunThere) {
  // 1e12 N on a 1.2 kg link: MuJoCo flags the acceleration and resets the
  // state, which the run must report rather than track on from q = 0.
  const RunResult run = runClosedLoop(
      loadConfig(kDisturbance, {"duration_s=2.5", "task.score_from_s=0",
                                "disturbance.pushes=[{\"start_s\": 1.0, \"duration_s\": 0.1, "
                                "\"force_n\": [1e12, 0, 0]}]"}));
  EXPECT_EQ(run.metrics["status"], "diverged");
  EXPECT_EQ(run.metrics["diverged_at_cycle"], 1000);
  EXPECT_EQ(run.metrics["cycles"], 1001);
  EXPECT_TRUE(run.metrics["tracking_error_mm"]["rms"].is_number());
}

TEST(ClosedLoop, OneMicrosecondWallClockBudgetMissesEveryCycle) {
  const RunResult run = runClosedLoop(shortCircle(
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
    return runClosedLoop(shortCircle(0.3, extra));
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

TEST(ClosedLoop, EqualComputeRunsItsCalibratedCountDeterministically) {
  const RunResult equal =
      runClosedLoop(shortCircle(0.3, {"task.score_from_s=0", "solver.budget.mode=equal_compute",
                                      "solver.budget.wall_us=300"}));
  ASSERT_EQ(equal.metrics["status"], "ok");
  const nlohmann::json& calibration = equal.metrics["budget"]["calibration"];
  const int count = calibration["iterations"];
  EXPECT_GE(count, 1);
  EXPECT_GT(calibration["per_iteration_us"].get<double>(), 0);
  EXPECT_EQ(equal.metrics["budget"]["iterations"], count);
  EXPECT_EQ(equal.metrics["iterations_per_cycle"]["min"], count);
  EXPECT_EQ(equal.metrics["iterations_per_cycle"]["max"], count);

  const RunResult fixed = runClosedLoop(shortCircle(
      0.3, {"task.score_from_s=0", "solver.budget.iterations=" + std::to_string(count)}));
  for (const char* key : {"tracking_error_mm", "running_cost", "cycles"})
    EXPECT_EQ(equal.metrics[key], fixed.metrics[key]) << key;
}

TEST(ClosedLoop, PushResponsesAreMeasuredAgainstTheUndisturbedRun) {
  const RunResult run = runClosedLoop(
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
