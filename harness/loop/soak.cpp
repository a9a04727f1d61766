#include "harness/loop/soak.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include "harness/loop/build_info.h"
#include "harness/loop/closed_loop.h"
#include "harness/loop/metrics.h"
#include "solvers/budget.h"

namespace mpc {
namespace {

struct Sample {
  double t_s, wall_s, rss_kb, solve_p50_us, solve_p99_us, solve_max_us, tracking_max_mm;
  long deadline_misses;
};

// Resident memory in kB from /proc/self/statm's second field (pages), read
// into a buffer of the stack: no allocation. NaN when unreadable.
double residentKb() {
  char text[128];
  const int fd = open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return NAN;
  const ssize_t n = read(fd, text, sizeof text - 1);
  close(fd);
  if (n <= 0) return NAN;
  text[n] = '\0';
  char* end = nullptr;
  (void)std::strtol(text, &end, 10);  // the total program size
  const long resident = std::strtol(end, nullptr, 10);
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1024;
}

// Collects a window of cycles and closes it into a sample every `every` cycles.
class Sampler {
 public:
  Sampler(long every, long cycles) : every_(every) {
    window_us_.reserve(static_cast<size_t>(every));
    samples_.reserve(static_cast<size_t>(cycles / every + 1));
  }
  void cycle(const CycleRecord& r) {
    window_us_.push_back(r.solve_time_us);
    tracking_max_mm_ = std::max(tracking_max_mm_, r.tracking_error_mm);
    misses_ += r.deadline_miss;
    if (static_cast<long>(window_us_.size()) == every_) closeWindow(r.t_s);
  }
  const std::vector<Sample>& samples() const { return samples_; }

 private:
  // The nearest-rank quantile p of the window (reordered in place).
  double quantile(double p) {
    const size_t rank = std::clamp<size_t>(
        static_cast<size_t>(std::ceil(p * static_cast<double>(window_us_.size()))), 1,
        window_us_.size());
    std::nth_element(window_us_.begin(), window_us_.begin() + (rank - 1), window_us_.end());
    return window_us_[rank - 1];
  }
  void closeWindow(double t_s) {
    Sample s{};
    s.t_s = t_s;
    s.wall_s = wall_.us() * 1e-6;
    s.rss_kb = residentKb();
    s.solve_p50_us = quantile(0.5);
    s.solve_p99_us = quantile(0.99);
    s.solve_max_us = quantile(1.0);
    s.tracking_max_mm = tracking_max_mm_;
    s.deadline_misses = misses_;
    samples_.push_back(s);
    window_us_.clear();
    tracking_max_mm_ = 0;
    misses_ = 0;
  }
  const long every_;
  std::vector<double> window_us_;
  double tracking_max_mm_ = 0;
  long misses_ = 0;
  std::vector<Sample> samples_;
  Stopwatch wall_;
};

nlohmann::json samplesJson(const std::vector<Sample>& samples) {
  nlohmann::json rows = nlohmann::json::array();
  for (const Sample& s : samples)
    rows.push_back({{"t_s", s.t_s},
                    {"wall_s", s.wall_s},
                    {"rss_kb", finiteOrNull(s.rss_kb)},
                    {"solve_time_us", {{"p50", s.solve_p50_us},
                                       {"p99", s.solve_p99_us},
                                       {"max", s.solve_max_us}}},
                    {"tracking_error_max_mm", s.tracking_max_mm},
                    {"deadline_misses", s.deadline_misses}});
  return rows;
}

}  // namespace

nlohmann::json randomPushes(unsigned seed, double first_s, double duration_s) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> gap(1.5, 4.5), length(0.05, 0.5), magnitude(5, 40);
  std::normal_distribution<double> normal;
  nlohmann::json pushes = nlohmann::json::array();
  for (double t = first_s + gap(rng);; t += gap(rng)) {
    const double d = length(rng);
    if (t + d > duration_s) break;
    Eigen::Vector3d direction;
    do
      for (int i = 0; i < 3; ++i) direction[i] = normal(rng);  // in order: deterministic
    while (direction.norm() < 1e-9);
    const Eigen::Vector3d f = magnitude(rng) * direction.normalized();
    pushes.push_back({{"start_s", t}, {"duration_s", d}, {"force_n", {f.x(), f.y(), f.z()}}});
  }
  return pushes;
}

nlohmann::json runSoak(const Config& c, const Assembly& a, const SoakOptions& soak) {
  if (!(soak.sample_s > 0 && soak.sample_s <= c.duration_s))
    throw InputError("--sample-s: must be in (0, duration_s = " + std::to_string(c.duration_s) +
                     "] (got " + std::to_string(soak.sample_s) + ")");
  const double dt = c.plant.timestep_s;
  const long every = std::max<long>(1, std::lround(soak.sample_s / dt));
  Sampler sampler(every, cycleCount(c.duration_s, dt));
  RunOptions options;
  options.progress = true;
  options.on_cycle = [&](const CycleRecord& r) { sampler.cycle(r); };
  const double rss_before_kb = residentKb();
  Stopwatch wall;
  const LoopOutcome loop = runLoop(c, a, options);
  nlohmann::json result = {{"solver", c.solver.name},
                           {"scenario", c.scenario},
                           {"run", runIdentity(c)},
                           {"run_label", runLabel(c)},
                           {"status", loop.diverged ? "diverged" : "ok"},
                           {"cycles", loop.cycles},
                           {"plant_timestep_s", dt},
                           {"seed", soak.seed},
                           {"pushes", c.disturbance.pushes.size()},
                           {"sample_s", every * dt},
                           {"sampled_in", "simulated time"},
                           {"rss_before_loop_kb", finiteOrNull(rss_before_kb)},
                           {"samples", samplesJson(sampler.samples())},
                           {"budget", loop.budget},
                           {"warmup", loop.warmup},
                           {"solve_status_counts", loop.status_counts},
                           {"wall_time_s", wall.us() * 1e-6},
                           {"build", buildInfo()}};
  if (loop.diverged) {
    result["diverged_at_cycle"] = loop.diverged_at;
    result["divergence"] = loop.cause;
  }
  return result;
}

}  // namespace mpc
