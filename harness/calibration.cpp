#include "harness/calibration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "solvers/budget.h"
#include "solvers/registry.h"

namespace mpc {

namespace {
double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
}  // namespace

nlohmann::json toJson(const Calibration& c) {
  return {{"small_iterations", c.small_iterations},
          {"large_iterations", c.large_iterations},
          {"repeats", c.repeats},
          {"small_us", c.small_us},
          {"large_us", c.large_us},
          {"intercept_us", c.intercept_us},
          {"per_iteration_us", c.per_iteration_us},
          {"iterations", c.iterations}};
}

Calibration calibrateIterations(const SolverConfig& config, Ocp& ocp, const Trajectory& warm,
                                double wall_us) {
  Calibration c;
  auto solver = makeSolver(config.name, config.params);
  std::vector<double> small, large;
  // Alternating the two sizes spreads slow phases of the machine over both.
  for (int r = 0; r < c.repeats; ++r)
    for (int k : {c.small_iterations, c.large_iterations}) {
      Trajectory t = warm;
      Stopwatch clock;
      const SolveResult result = solver->solve(ocp, t, Budget{k, 0, 0});
      const double us = clock.us();
      if (result.iterations != k) {
        const std::string what = "equal_compute calibration: " + config.name + " stopped after " +
                                 std::to_string(result.iterations) + " of " + std::to_string(k) +
                                 " iterations (" + toString(result.status) + ")";
        if (result.status == SolveStatus::Diverged) throw CalibrationDiverged(what);
        throw std::runtime_error(what);
      }
      (k == c.small_iterations ? small : large).push_back(us);
    }
  c.small_us = median(small);
  c.large_us = median(large);
  c.per_iteration_us = (c.large_us - c.small_us) / (c.large_iterations - c.small_iterations);
  if (!(c.per_iteration_us > 0))
    throw std::runtime_error("equal_compute calibration: " + config.name +
                             "'s solve time does not grow with its iterations");
  c.intercept_us = c.small_us - c.per_iteration_us * c.small_iterations;
  const double fit = std::floor((wall_us - c.intercept_us) / c.per_iteration_us);
  c.iterations = static_cast<int>(std::clamp(fit, 1.0, 1e6));
  return c;
}

}  // namespace mpc
