#include "harness/loop/calibration.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "harness/loop/metrics.h"

namespace mpc {

namespace {

// Each problem's median over its repeats at one count, sorted.
std::vector<double> problemMedians(const std::vector<std::vector<double>>& per_problem) {
  std::vector<double> medians;
  for (std::vector<double> repeats : per_problem) {
    std::sort(repeats.begin(), repeats.end());
    medians.push_back(percentile(repeats, 0.5));
  }
  std::sort(medians.begin(), medians.end());
  return medians;
}

nlohmann::json toJson(const ProblemTimings& t) {
  nlohmann::json j = {{"small_iterations", t.small_iterations},
                      {"large_iterations", t.large_iterations},
                      {"repeats", t.repeats},
                      {"problems", t.t_s.size()},
                      {"t_s", t.t_s},
                      {"small_us", t.small_us},
                      {"large_us", t.large_us},
                      {"skipped", t.skipped}};
  if (t.skipped > 0) j["skipped_reason"] = t.skipped_reason;
  return j;
}

}  // namespace

std::vector<size_t> evenlySpaced(size_t first, size_t end, size_t count) {
  std::vector<size_t> out;
  if (end <= first || count == 0) return out;
  const size_t span = end - first;
  if (span <= count) {
    for (size_t i = first; i < end; ++i) out.push_back(i);
    return out;
  }
  for (size_t i = 0; i < count; ++i) out.push_back(first + i * span / count);
  return out;
}

ProblemTimings timeProblems(const Config& c, const Assembly& a, const SolverConfig& config,
                            const std::vector<SampledProblem>& problems) {
  ProblemTimings out;
  Controller controller(c, a, config);
  const size_t n = problems.size();
  std::vector<std::vector<double>> small(n), large(n);
  std::vector<std::string> stopped(n);  // why a problem's timed solve stopped early
  // Each round times every problem once, so that a slow phase of the machine
  // (another process on the core for milliseconds) lands in one repeat of the
  // problems it covers, which their medians drop, rather than in every repeat
  // of a few; alternating the two counts spreads it over both.
  for (int r = 0; r < out.repeats; ++r)
    for (size_t i = 0; i < n; ++i) {
      if (!stopped[i].empty()) continue;
      const SampledProblem& p = problems[i];
      for (int k : {out.small_iterations, out.large_iterations}) {
        controller.pose(p);
        const SolveResult& result = controller.solve(Budget{k, 0, 0});
        const double us = controller.solveUs();
        if (result.iterations != k) {
          std::ostringstream why;
          why << toString(result.status) << " after " << result.iterations << " of " << k
              << " iterations at t = " << p.t_s << " s";
          stopped[i] = why.str();
          out.skipped_diverged = out.skipped_diverged || result.status == SolveStatus::Diverged;
          break;
        }
        (k == out.small_iterations ? small : large)[i].push_back(us);
      }
    }
  for (size_t i = 0; i < n; ++i) {
    if (!stopped[i].empty()) {
      if (out.skipped++ == 0) out.skipped_reason = stopped[i];
      continue;
    }
    out.t_s.push_back(problems[i].t_s);
    out.small_us.push_back(small[i]);
    out.large_us.push_back(large[i]);
  }
  return out;
}

LineFit fitLine(const ProblemTimings& t, double quantile) {
  if (t.small_us.empty() || t.large_us.empty())
    throw std::runtime_error("no problem was timed to both iteration counts");
  const double small_us = percentile(problemMedians(t.small_us), quantile);
  const double large_us = percentile(problemMedians(t.large_us), quantile);
  LineFit fit;
  fit.quantile = quantile;
  fit.per_iteration_us = (large_us - small_us) / (t.large_iterations - t.small_iterations);
  fit.intercept_us = small_us - fit.per_iteration_us * t.small_iterations;
  return fit;
}

int iterationsWithin(const LineFit& fit, double wall_us) {
  if (!(fit.per_iteration_us > 0))
    throw std::runtime_error("the solve time does not grow with the iteration count");
  const double k = std::floor((wall_us - fit.intercept_us) / fit.per_iteration_us);
  return static_cast<int>(std::clamp(k, 1.0, 1e6));
}

nlohmann::json toJson(const Calibration& c) {
  nlohmann::json j = toJson(c.timings);
  j.update({{"quantile", c.fit.quantile},
            {"headroom", kCalibrationHeadroom},
            {"intercept_us", c.fit.intercept_us},
            {"per_iteration_us", c.fit.per_iteration_us},
            {"iterations", c.iterations},
            {"predicted_us", c.predicted_us}});
  return j;
}

Calibration calibrateIterations(const Config& config, const Assembly& assembly,
                                const SolverConfig& solver,
                                const std::vector<SampledProblem>& problems) {
  Calibration c;
  c.timings = timeProblems(config, assembly, solver, problems);
  const std::string what = "equal_compute calibration: " + solver.name + ": ";
  if (c.timings.t_s.empty()) {
    const std::string why = what + (c.timings.skipped == 0
                                        ? std::string("no problem to time")
                                        : "no problem could be timed (" +
                                              c.timings.skipped_reason + ")");
    if (c.timings.skipped_diverged) throw CalibrationDiverged(why);
    throw std::runtime_error(why);
  }
  c.fit = fitLine(c.timings, kCalibrationQuantile);
  try {
    c.iterations = iterationsWithin(c.fit, (1 - kCalibrationHeadroom) * solver.budget.wall_us);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(what + e.what());
  }
  c.predicted_us = c.fit.intercept_us + c.fit.per_iteration_us * c.iterations;
  return c;
}

nlohmann::json perIterationFit(const Config& config, const Assembly& assembly,
                              const std::vector<SampledProblem>& problems) {
  const ProblemTimings timings = timeProblems(config, assembly, config.solver, problems);
  nlohmann::json j = toJson(timings);
  j["quantile"] = 0.5;
  if (timings.t_s.empty()) {
    j["intercept_us"] = j["per_iteration_us"] = nullptr;
    return j;
  }
  const LineFit fit = fitLine(timings, 0.5);
  j["intercept_us"] = fit.intercept_us;
  j["per_iteration_us"] = fit.per_iteration_us;
  return j;
}

}  // namespace mpc
