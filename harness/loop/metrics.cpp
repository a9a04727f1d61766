#include "harness/loop/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mpc {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
// Recovery: the deviation must stay below the threshold this long, so that
// one crossing during an oscillation does not count.
const double kRecoveryHold_s = 0.1;
const double kBaselineWindow_s = 0.5;
const double kRecoveryFloor_mm = 10.0;
// A cycle counts as violating a constraint above this (in the family's unit).
const double kViolationThreshold = 1e-4;

double mean(const std::vector<double>& v) {
  return v.empty() ? kNaN : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? kNaN : std::sqrt(s / v.size());
}

std::vector<double> sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v;
}

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

double maxOf(const std::vector<double>& v) {
  return v.empty() ? kNaN : *std::max_element(v.begin(), v.end());
}

// Pushes that overlap or meet, directly or through others, are one
// disturbance: from the first one's start to the last one's end, with no time
// between them in which the arm could recover from one alone.
struct Disturbance {
  double start_s, end_s;
  double next_start_s;  // of the first push after it, or the run's end
};

// Per push (in config order), the disturbance it belongs to.
std::vector<Disturbance> disturbances(const std::vector<Push>& pushes, double duration_s) {
  std::vector<size_t> order(pushes.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return pushes[a].start_s < pushes[b].start_s; });
  std::vector<Disturbance> of(pushes.size());
  for (size_t first = 0; first < order.size();) {
    const Push& head = pushes[order[first]];
    double end_s = head.start_s + head.duration_s;
    size_t last = first + 1;  // one past the disturbance's last push
    for (; last < order.size() && pushes[order[last]].start_s <= end_s; ++last)
      end_s = std::max(end_s, pushes[order[last]].start_s + pushes[order[last]].duration_s);
    const double next_s = last < order.size() ? pushes[order[last]].start_s : duration_s;
    for (size_t i = first; i < last; ++i)
      of[order[i]] = {head.start_s, end_s, next_s};
    first = last;
  }
  return of;
}

nlohmann::json pushMetrics(const Config& config, const std::vector<CycleRecord>& cycles,
                           const std::vector<CycleRecord>& reference, double dt) {
  nlohmann::json out = nlohmann::json::array();
  const auto& pushes = config.disturbance.pushes;
  const std::vector<Disturbance> disturbance_of = disturbances(pushes, config.duration_s);
  const size_t n = std::min(cycles.size(), reference.size());
  std::vector<double> deviation(n);
  for (size_t i = 0; i < n; ++i) deviation[i] = 1000 * (cycles[i].ee_m - reference[i].ee_m).norm();

  for (size_t p = 0; p < pushes.size(); ++p) {
    const Push& push = pushes[p];
    const Disturbance& disturbance = disturbance_of[p];
    // The peak is the push's own, up to the next push's start; the baseline
    // before it and the recovery after it are its disturbance's.
    const size_t start = std::min(cycleAt(push.start_s, dt), n);
    double next_start_s = config.duration_s;
    for (const Push& other : pushes)
      if (other.start_s > push.start_s) next_start_s = std::min(next_start_s, other.start_s);
    const size_t limit = std::min(n, cycleAt(next_start_s, dt));
    const size_t first_start = std::min(cycleAt(disturbance.start_s, dt), n);
    const size_t before =
        std::min(cycleAt(disturbance.start_s - kBaselineWindow_s, dt), first_start);
    const size_t end = std::min(cycleAt(disturbance.end_s, dt), n);
    const size_t recovery_limit = std::min(n, cycleAt(disturbance.next_start_s, dt));

    const std::vector<double> deviation_before(deviation.begin() + before,
                                               deviation.begin() + first_start);
    const std::vector<double> deviation_after(deviation.begin() + start, deviation.begin() + limit);
    std::vector<double> error_before, error_after;
    for (size_t i = before; i < first_start; ++i)
      error_before.push_back(cycles[i].tracking_error_mm);
    for (size_t i = start; i < limit; ++i) error_after.push_back(cycles[i].tracking_error_mm);
    const double floor = rms(deviation_before);
    const double threshold = std::isnan(floor) ? kNaN : std::max(2 * floor, kRecoveryFloor_mm);

    double recovery = kNaN;
    const size_t hold = cycleAt(kRecoveryHold_s, dt);
    size_t below = 0;  // consecutive cycles below the threshold so far
    for (size_t i = end; i < recovery_limit && std::isnan(recovery); ++i) {
      below = deviation[i] < threshold ? below + 1 : 0;
      if (below >= hold || (below > 0 && i + 1 == cycles.size()))
        recovery = (i + 1 - below - end) * dt;
    }
    out.push_back({{"start_s", push.start_s},
                   {"end_s", push.start_s + push.duration_s},
                   {"force_n", vec3(push.force_n)},
                   {"peak_deviation_mm", finiteOrNull(maxOf(deviation_after))},
                   {"deviation_before_mm", finiteOrNull(floor)},
                   {"recovery_threshold_mm", finiteOrNull(threshold)},
                   {"recovered", !std::isnan(recovery)},
                   {"recovery_time_s", finiteOrNull(recovery)},
                   {"peak_tracking_error_mm", finiteOrNull(maxOf(error_after))},
                   {"tracking_rms_before_mm", finiteOrNull(rms(error_before))}});
  }
  return out;
}

}  // namespace

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double rank = std::ceil(p * sorted.size());
  return sorted[std::clamp<size_t>(static_cast<size_t>(rank), 1, sorted.size()) - 1];
}

nlohmann::json finiteOrNull(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json violationMetrics(const std::vector<double>& violation, double dt_s) {
  double integral = 0;
  size_t violating = 0;
  for (double v : violation) {
    integral += v * dt_s;
    violating += v > kViolationThreshold;
  }
  return {{"max_violation", finiteOrNull(maxOf(violation))},
          {"violation_integral", finiteOrNull(integral)},
          {"violating_fraction",
           finiteOrNull(violation.empty() ? kNaN
                                          : static_cast<double>(violating) / violation.size())}};
}

nlohmann::json constraintMetrics(const Config& config, const ConstraintSet& constraints,
                                 const std::vector<double>& violations, double dt) {
  const size_t families = constraints.families().size();
  const size_t cycles = families == 0 ? 0 : violations.size() / families;
  const double score_to_s = std::min(config.task.score_to_s, config.duration_s);
  const size_t from = std::min(cycleAt(config.task.score_from_s, dt), cycles);
  const size_t to = std::min(cycleAt(score_to_s, dt), cycles);
  nlohmann::json out = nlohmann::json::object();
  std::vector<double> scored;
  for (size_t f = 0; f < families; ++f) {
    scored.clear();
    for (size_t i = from; i < to; ++i) scored.push_back(violations[i * families + f]);
    const std::string& name = constraints.families()[f].name;
    out[name] = violationMetrics(scored, dt);
  }
  return out;
}

nlohmann::json cycleMetrics(const Config& config, const std::vector<CycleRecord>& cycles,
                            const std::vector<CycleRecord>& reference, double dt) {
  const double score_to_s = std::min(config.task.score_to_s, config.duration_s);
  const size_t from = std::min(cycleAt(config.task.score_from_s, dt), cycles.size());
  const size_t to = std::min(cycleAt(score_to_s, dt), cycles.size());

  const std::vector<Cost>& terms = config.ocp.costs;
  std::vector<double> error, total, torque_violation;
  std::vector<std::vector<double>> term_values(terms.size());
  for (size_t i = from; i < to; ++i) {
    const CycleRecord& c = cycles[i];
    torque_violation.push_back(c.torque_violation_nm);
    error.push_back(c.tracking_error_mm);
    total.push_back(c.cost.total());
    for (size_t j = 0; j < terms.size(); ++j) term_values[j].push_back(c.cost[j]);
  }
  std::vector<double> solve_us, iterations;
  size_t misses = 0, saturated = 0;
  for (const CycleRecord& c : cycles) {
    solve_us.push_back(c.solve_time_us);
    iterations.push_back(c.iterations);
    misses += c.deadline_miss;
    saturated += c.saturated;
  }
  const auto error_sorted = sorted(error);
  const auto solve_sorted = sorted(solve_us);
  const double total_iterations = std::accumulate(iterations.begin(), iterations.end(), 0.0);
  const double total_solve_us = std::accumulate(solve_us.begin(), solve_us.end(), 0.0);

  nlohmann::json m = {
      {"scored_window_s", {config.task.score_from_s, score_to_s}},
      {"scored_cycles", to - from},
      {"tracking_error_mm",
       {{"rms", finiteOrNull(rms(error))},
        {"p95", finiteOrNull(percentile(error_sorted, 0.95))},
        {"max", finiteOrNull(percentile(error_sorted, 1.0))}}},
      {"running_cost", {{"mean", finiteOrNull(mean(total))}}},
      {"solve_time_us",
       {{"mean", finiteOrNull(mean(solve_us))},
        {"p50", finiteOrNull(percentile(solve_sorted, 0.5))},
        {"p99", finiteOrNull(percentile(solve_sorted, 0.99))},
        {"max", finiteOrNull(percentile(solve_sorted, 1.0))}}},
      {"iterations_per_cycle",
       {{"mean", finiteOrNull(mean(iterations))},
        {"min", finiteOrNull(iterations.empty()
                                 ? kNaN
                                 : *std::min_element(iterations.begin(), iterations.end()))},
        {"max", finiteOrNull(maxOf(iterations))}}},
      {"time_per_iteration",
       {{"mean_us",
         finiteOrNull(total_iterations > 0 ? total_solve_us / total_iterations : kNaN)}}},
      {"deadline_misses", misses},
      {"torque_saturation_fraction",
       finiteOrNull(cycles.empty() ? kNaN : static_cast<double>(saturated) / cycles.size())}};
  if (config.ocp.control_bounds.enabled())
    m["constraints"]["torque"] = violationMetrics(torque_violation, dt);
  for (size_t j = 0; j < terms.size(); ++j)
    m["running_cost"][terms[j].name()] = finiteOrNull(mean(term_values[j]));
  if (!config.disturbance.pushes.empty()) m["pushes"] = pushMetrics(config, cycles, reference, dt);
  return m;
}

}  // namespace mpc
