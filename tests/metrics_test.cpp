#include <gtest/gtest.h>

#include <cmath>

#include "harness/loop/metrics.h"
#include "harness_support.h"

namespace mpc {
namespace {

using test::kDisturbance;
using test::shortCircle;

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

// A metric's number, NaN for null: a failed comparison then reports the value.
double orNaN(const nlohmann::json& value) {
  return value.is_number() ? value.get<double>() : std::nan("");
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

TEST(Metrics, OverlappingPushesRecoverTogetherFromTheEndOfTheLastOfThem) {
  // A 1..2 s overlaps B 1.5..3 s, which overlaps C 2.5..3.5 s (A and C do not
  // meet): one disturbance, from 1 to 3.5 s. D at 4.5 s is on its own.
  const Config config = loadConfig(
      kDisturbance, {"duration_s=6", "task.score_from_s=0",
                     "disturbance.pushes=[{\"start_s\": 1, \"duration_s\": 1}, "
                     "{\"start_s\": 1.5, \"duration_s\": 1.5}, {\"start_s\": 2.5, "
                     "\"duration_s\": 1}, {\"start_s\": 4.5, \"duration_s\": 0.5}]"});
  // 50 mm under A alone, 80 mm from B's start, 5 mm from 3.6 s; D moves the
  // arm by 30 mm until 5.2 s.
  const auto run = cyclesWithDeviation(6000, [](size_t i) {
    return i >= 1000 && i < 1500 ? 50.0 : i >= 1500 && i < 3600 ? 80.0
                                      : i >= 4500 && i < 5200   ? 30.0
                                                                : 5.0;
  });
  const auto reference = cyclesWithDeviation(6000, [](size_t) { return 0.0; });
  const nlohmann::json pushes = cycleMetrics(config, run, reference, 1e-3)["pushes"];
  ASSERT_EQ(pushes.size(), 4u);
  for (int p = 0; p < 3; ++p) {
    // The baseline is the 0.5 s before A for all three: B's own 0.5 s lie
    // under A, and twice that (100 mm) would pass an arm still 80 mm off.
    EXPECT_DOUBLE_EQ(pushes[p]["deviation_before_mm"].get<double>(), 5.0) << "push " << p;
    EXPECT_EQ(pushes[p]["recovery_threshold_mm"], 10.0) << "push " << p;
    EXPECT_TRUE(pushes[p]["recovered"].get<bool>()) << "push " << p;
    // From C's end (3.5 s) to 3.6 s; measured from B's end (3 s) it would
    // count C's push as part of the recovery.
    EXPECT_NEAR(orNaN(pushes[p]["recovery_time_s"]), 0.1, 1e-12) << "push " << p;
  }
  // Peaks stay each push's own, until the next push starts.
  EXPECT_EQ(pushes[0]["peak_deviation_mm"], 50.0);
  EXPECT_EQ(pushes[1]["peak_deviation_mm"], 80.0);
  EXPECT_TRUE(pushes[3]["recovered"].get<bool>());
  EXPECT_NEAR(orNaN(pushes[3]["recovery_time_s"]), 0.2, 1e-12);
}

}  // namespace
}  // namespace mpc
