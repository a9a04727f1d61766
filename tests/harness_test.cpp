#include <gtest/gtest.h>

#include <cmath>

#include "harness/closed_loop.h"
#include "harness/config.h"
#include "harness/metrics.h"
#include "harness/scenario.h"
#include "solvers/registry.h"

namespace mpc {
namespace {

const std::string kCircle = std::string(MPC_SOURCE_DIR) + "/configs/circle.json";
const std::string kDisturbance = std::string(MPC_SOURCE_DIR) + "/configs/disturbance.json";

// The circle config cut to a short run that still covers the circle's start
// at 2 s (AGD takes ~0.1 ms per cycle; the whole file stays within seconds).
Config shortCircle(double duration_s, std::vector<std::string> overrides = {}) {
  overrides.insert(overrides.begin(), "duration_s=" + std::to_string(duration_s));
  return loadConfig(kCircle, overrides);
}

// What differs between two runs of one config by timing alone (configs/README.md).
nlohmann::json withoutTiming(nlohmann::json m) {
  for (const char* key :
       {"solve_time_us", "time_per_iteration", "deadline_misses", "wall_time_s", "build"})
    m.erase(key);
  m["warmup"].erase("elapsed_us");
  m["budget"].erase("calibration");
  return m;
}

TEST(Config, CircleJsonSpellsOutTheDefaults) {
  const nlohmann::json defaults = toJson(parseConfig(nlohmann::json::object(), ""));
  EXPECT_EQ(toJson(loadConfig(kCircle)), defaults);
  nlohmann::json disturbance_defaults =
      toJson(parseConfig(nlohmann::json{{"scenario", "disturbance"}}, ""));
  EXPECT_EQ(toJson(loadConfig(kDisturbance)), disturbance_defaults);
  EXPECT_EQ(disturbance_defaults["disturbance"]["pushes"].size(), 4u);
}

TEST(Config, ResolvedConfigParsesBackToItself) {
  const nlohmann::json resolved =
      toJson(loadConfig(kDisturbance, {"solver.budget.mode=wall_clock", "ocp.horizon=7"}));
  EXPECT_EQ(toJson(parseConfig(resolved, "/elsewhere")), resolved);
  EXPECT_EQ(resolved["solver"]["params"], makeSolver("agd")->parameters());
}

TEST(Config, ErrorsNameTheKeyPath) {
  auto message = [](const nlohmann::json& doc) {
    try {
      parseConfig(doc, "");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({{"ocp", {{"weights", {{"ee_trackin", 1}}}}}}),
            "ocp.weights.ee_trackin: unknown key");
  EXPECT_EQ(message({{"ocp", {{"dt_s", -1}}}}), "ocp.dt_s: must be in (0, 1] (got -1)");
  EXPECT_EQ(message({{"disturbance", {{"pushes", {{{"start_s", 1}}}}}}}),
            "disturbance.pushes: scenario 'circle' has no pushes (use scenario 'disturbance')");
  EXPECT_EQ(message({{"scenario", "disturbance"},
                     {"duration_s", 3},
                     {"disturbance", {{"pushes", {{{"start_s", 1}, {"force_n", {1, 2}}}}}}}}),
            "disturbance.pushes[0].force_n: must be an array of 3 numbers (got [1,2])");
}

TEST(Config, TheScoredWindowMustHoldACycleAsTheMetricsCountThem) {
  // One cycle (t = 2.000 s), though 2.001 - 2.0 < 0.001 in doubles.
  EXPECT_NO_THROW(parseConfig({{"task", {{"score_from_s", 2.0}, {"score_to_s", 2.001}}}}, ""));
  // 2001 cycles, the last at 2.000 s: a window from 2.0001 s holds none.
  EXPECT_THROW(parseConfig({{"duration_s", 2.0014}, {"task", {{"score_from_s", 2.0001}}}}, ""),
               InputError);
}

TEST(Config, OverridesTakeJsonOrBareStrings) {
  nlohmann::json doc = {{"solver", {{"name", "agd"}}}};
  EXPECT_EQ(applyOverride(doc, "solver.name=ddp"), "solver.name");
  EXPECT_EQ(doc["solver"]["name"], "ddp");
  applyOverride(doc, "solver.name=\"gd\"");
  EXPECT_EQ(doc["solver"]["name"], "gd");
  applyOverride(doc, "task.center_m=[0.5,0,0.3]");
  EXPECT_EQ(doc["task"]["center_m"], nlohmann::json({0.5, 0, 0.3}));
  applyOverride(doc, "solver.budget.iterations=4");
  EXPECT_TRUE(doc["solver"]["budget"]["iterations"].is_number_integer());
  EXPECT_THROW(applyOverride(doc, "solver.name.x=1"), InputError);
  EXPECT_THROW(applyOverride(doc, "solver..name=1"), InputError);
}

TEST(Scenario, TargetIsInactiveBeforeTheStartThenOnTheCircle) {
  const TaskConfig task;
  EXPECT_FALSE(targetAt(task, 1.999).active);
  EXPECT_EQ(targetAt(task, 1.999).p, task.center_m);
  const Target quarter = targetAt(task, task.start_s + M_PI / 2 / task.omega_rad_s);
  EXPECT_TRUE(quarter.active);
  EXPECT_LT((quarter.p - (task.center_m + Eigen::Vector3d(0, 0.15, 0.15))).norm(), 1e-12);
}

// Synthetic cycles at 1 ms: the end-effector at x = deviation_mm(i) / 1000,
// the reference at the origin, the target at the origin too.
std::vector<CycleRecord> cyclesWithDeviation(size_t n, double (*deviation_mm)(size_t)) {
  std::vector<CycleRecord> cycles(n);
  for (size_t i = 0; i < n; ++i) {
    cycles[i].t_s = i * 1e-3;
    cycles[i].target_m.setZero();
    cycles[i].ee_m = Eigen::Vector3d(deviation_mm(i) / 1000, 0, 0);
    cycles[i].tracking_error_mm = deviation_mm(i);
    cycles[i].force_n.setZero();
  }
  return cycles;
}

TEST(Metrics, PercentilesAreNearestRankOverTheScoredWindow) {
  const Config config = shortCircle(0.2, {"task.score_from_s=0.1"});
  // Cycles 100..199 are scored, with errors 1..100 mm.
  const auto cycles = cyclesWithDeviation(200, [](size_t i) { return i < 100 ? 1e3 : i - 99.0; });
  const nlohmann::json m = cycleMetrics(config, cycles, {}, 1e-3);
  EXPECT_EQ(m["scored_cycles"], 100);
  EXPECT_EQ(m["tracking_error_mm"]["p95"], 95.0);
  EXPECT_EQ(m["tracking_error_mm"]["max"], 100.0);
  EXPECT_NEAR(m["tracking_error_mm"]["rms"].get<double>(), std::sqrt(101 * 201 / 6.0), 1e-9);
}

TEST(Metrics, RecoveryNeedsTheDeviationToStayBelowTheThresholdFor100ms) {
  const Config config =
      loadConfig(kDisturbance, {"duration_s=3", "task.score_from_s=0",
                                "disturbance.pushes=[{\"start_s\": 1, \"duration_s\": 0.5}]"});
  // 50 mm from the push until 1.7 s, then 5 mm but for a 20 mm blip at 1.75 s.
  const auto run = cyclesWithDeviation(3000, [](size_t i) {
    return i == 1750 ? 20.0 : i >= 1000 && i < 1700 ? 50.0 : 5.0;
  });
  const auto reference = cyclesWithDeviation(3000, [](size_t) { return 0.0; });
  const nlohmann::json push = cycleMetrics(config, run, reference, 1e-3)["pushes"].at(0);
  EXPECT_EQ(push["peak_deviation_mm"], 50.0);
  EXPECT_DOUBLE_EQ(push["deviation_before_mm"].get<double>(), 5.0);
  EXPECT_EQ(push["recovery_threshold_mm"], 10.0);
  // From the push's end (1.5 s) to 1.751 s, the start of the first 100 ms below 10 mm.
  EXPECT_NEAR(push["recovery_time_s"].get<double>(), 0.251, 1e-12);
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
