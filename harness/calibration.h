// The equal_compute budget: a wall-clock budget turned into a fixed iteration
// count per solver, so solvers get the same time per cycle and a run stays
// deterministic given the count. Warm solves of 1 and of K iterations are
// timed alternately, their medians fit t(k) = a + b k, and the count is
// max(1, floor((wall_us - a) / b)).
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "harness/config.h"
#include "solvers/solver.h"

namespace mpc {

struct Calibration {
  int small_iterations = 1;
  int large_iterations = 20;
  int repeats = 21;
  double small_us = 0, large_us = 0;              // median solve times
  double intercept_us = 0, per_iteration_us = 0;  // a, b
  int iterations = 0;                             // the count for wall_us
};
nlohmann::json toJson(const Calibration& c);

// A solver that diverged while being timed: a result (the run diverged), not
// a failure of the harness.
class CalibrationDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Times solves of the OCP as it stands (x0, targets) from `warm`, on a fresh
// solver made from `solver`, so the caller's solver state is untouched.
// Throws CalibrationDiverged when a timed solve diverges, std::runtime_error
// when one stops early otherwise or time does not grow with the iteration
// count (no line can be fitted).
Calibration calibrateIterations(const SolverConfig& solver, Ocp& ocp, const Trajectory& warm,
                                double wall_us);

}  // namespace mpc
