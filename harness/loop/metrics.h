// What a closed-loop run records per control cycle, and the statistics the
// metrics file reports from it (configs/README.md defines each one).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/loop/settings.h"

namespace mpc {

struct CycleRecord {
  double t_s = 0;
  Eigen::Vector3d target_m, ee_m;  // the current target; the plant's end-effector site
  double tracking_error_mm = 0;
  TermValues cost;  // on the measured state and the applied torque, by the OCP's term list
  double solve_time_us = 0;
  int iterations = 0;
  Eigen::Vector3d force_n;     // the external force on the disturbance body
  bool deadline_miss = false;  // solve_time_us > the cycle's deadline
  bool saturated = false;      // the torque was clamped to its limits
  // How far the commanded torque (before the plant's clamp) lies outside the
  // OCP's control bounds, N m (0 without them).
  double torque_violation_nm = 0;
};

// One constraint family's violation over the scored window, from its
// per-cycle violation (>= 0): max_violation, violation_integral (the sum
// times the cycle time dt_s) and violating_fraction (of the cycles, those
// violating by more than 1e-4).
nlohmann::json violationMetrics(const std::vector<double>& violation, double dt_s);

// A JSON number, or null for NaN and infinities (an empty statistic), so a
// metrics file never depends on how a writer spells a non-finite value.
nlohmann::json finiteOrNull(double x);

// Nearest rank: the smallest value of the sorted values with at least a
// fraction p of them at or below it; NaN when there are none.
double percentile(const std::vector<double>& sorted, double p);

// tracking_error_mm, running_cost, solve_time_us, iterations_per_cycle,
// time_per_iteration, deadline_misses, torque_saturation_fraction,
// scored_window_s, scored_cycles, constraints.<family> (violationMetrics)
// for the constraint families the OCP has, and, for runs with pushes, pushes: each
// push's response measured against `reference`, the same run without pushes.
// violationMetrics of every family of the run over the scored window, keyed
// by name (each in its unit: m, rad, rad/s): violations holds each cycle's
// families in the set's order.
nlohmann::json constraintMetrics(const Config& config, const ConstraintSet& constraints,
                                 const std::vector<double>& violations, double plant_dt_s);

nlohmann::json cycleMetrics(const Config& config, const std::vector<CycleRecord>& cycles,
                            const std::vector<CycleRecord>& reference, double plant_dt_s);

}  // namespace mpc
