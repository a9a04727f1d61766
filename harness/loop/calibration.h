// Timing solves on problems of the task itself, for two uses
// (configs/README.md: "The control cycle", `equal_compute`; "Metrics"):
// - the equal_compute budget: a wall-clock budget turned into a fixed
//   iteration count per solver, the largest whose predicted p99 solve time
//   fits it, so that solvers get the same time per cycle;
// - per_iteration_fit: every run's cost per iteration as the slope of
//   t(k) = a + b k, apart from the per-solve overhead a.
// Both time warm solves of a small and a large count on sampled problems and
// fit the line through a quantile of the problems' times at the two counts.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "harness/loop/settings.h"
#include "harness/loop/assembly.h"
#include "harness/loop/controller.h"  // SampledProblem
#include "solvers/solver.h"

namespace mpc {

// `count` indices evenly spaced over [first, end), starting at first; all of
// them when the range holds fewer. The problems a run samples.
std::vector<size_t> evenlySpaced(size_t first, size_t end, size_t count);

// The two counts timed and the repeats of each per problem.
const int kSmallIterations = 1, kLargeIterations = 20, kTimingRepeats = 5;

// Per problem timed to both counts, its cycle time and the times of its
// solves at each count, one per repeat in the order timed.
struct ProblemTimings {
  int small_iterations = kSmallIterations;
  int large_iterations = kLargeIterations;
  int repeats = kTimingRepeats;
  std::vector<double> t_s;
  std::vector<std::vector<double>> small_us, large_us;
  int skipped = 0;             // problems with a timed solve that stopped before its count
  bool skipped_diverged = false;  // one of those solves diverged
  // The first of those solves, e.g. "diverged after 3 of 20 iterations".
  std::string skipped_reason;
};

// Each timed solve runs from a reset solver state and the problem's warm
// start (Controller::pose), on a controller of its own, so that neither the
// caller's solver nor the order of the problems changes what is timed. Each
// round times every problem once; a problem is skipped from its first solve
// that stops early.
ProblemTimings timeProblems(const Config& config, const Assembly& assembly,
                            const SolverConfig& solver,
                            const std::vector<SampledProblem>& problems);

// t(k) = a + b k through the nearest-rank `quantile` over the problems of
// their median times at the small and at the large count. The medians drop
// the machine's preemptions: a solve preempted for milliseconds is late at
// any count, so letting it set the count would only shrink the count (a
// quantile of all the solves once gave AGD 5 iterations instead of 66 to 96).
// Throws std::runtime_error when no problem was timed.
struct LineFit {
  double quantile = 0.5;
  double intercept_us = 0, per_iteration_us = 0;  // a, b
};
LineFit fitLine(const ProblemTimings& timings, double quantile);

// The largest k >= 1 with a + b k <= wall_us (1 when even one iteration is
// predicted over it: the first iteration always runs). Throws
// std::runtime_error when b <= 0 (no count can be read off the line).
int iterationsWithin(const LineFit& fit, double wall_us);

// The quantile of the equal_compute fit: p99, so that at most about 1 % of
// the task's problems are predicted over the budget (of the 100 sampled, the
// second slowest), where the median would put half of the solves late.
const double kCalibrationQuantile = 0.99;
// and the fraction of the budget that p99 may fill: in make reproduce (two
// jobs on two cores) the loop's own solves measured 6 % slower per iteration
// than the calibration's (AGD 10.28 against 9.67 us/it), which put 97 % of
// its cycles over a budget filled to the p99 exactly.
const double kCalibrationHeadroom = 0.10;

struct Calibration {
  ProblemTimings timings;
  LineFit fit;  // at kCalibrationQuantile
  int iterations = 0;
  double predicted_us = 0;  // a + b k at that count, <= (1 - headroom) wall_us
};
nlohmann::json toJson(const Calibration& c);

// A solver that diverged on every problem while being timed: a result (the
// run diverged), not a failure of the harness.
class CalibrationDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The count for solver.budget.wall_us from the problems. Throws
// CalibrationDiverged when no problem could be timed because a solve
// diverged, std::runtime_error when none could be timed otherwise or time
// does not grow with the iteration count.
Calibration calibrateIterations(const Config& config, const Assembly& assembly,
                                const SolverConfig& solver,
                                const std::vector<SampledProblem>& problems);

// per_iteration_fit without its "from": the median line (quantile 0.5, the
// typical solve) over the problems and their timings; the fit's fields null
// when no problem could be timed.
nlohmann::json perIterationFit(const Config& config, const Assembly& assembly,
                              const std::vector<SampledProblem>& problems);

}  // namespace mpc
