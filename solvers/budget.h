// The budget rules every solver shares: iteration count, wall clock (steady
// clock, predicted from the slowest iteration timed so far), tolerance.
#pragma once

#include <chrono>

#include "solvers/solver.h"

namespace mpc {

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double us() const {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start_)
        .count();
  }
  // Microseconds since the last lap (or construction).
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double d = std::chrono::duration<double, std::micro>(now - start_).count();
    start_ = now;
    return d;
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Drives a solve: `while (tracker.mayStart()) { ...; tracker.record(cost, g); }`.
class BudgetTracker {
 public:
  // Resets result (its trace's capacity kept) and reserves the trace for the
  // budget's iterations, so the loop does not allocate.
  BudgetTracker(const Budget& budget, SolveResult& result);
  // Whether another iteration fits; when not, sets the status and returns false.
  // The first iteration always runs.
  bool mayStart();
  // Before stepping: converged when grad_norm <= tolerance (sets the status).
  bool converged(double grad_norm);
  void record(double cost, double grad_norm);
  void diverged() { stop(SolveStatus::Diverged); }
  void failed() { stop(SolveStatus::Failed); }
  // Ends the solve: elapsed time, final cost and gradient norm.
  void finish(double cost, double grad_norm);

 private:
  void stop(SolveStatus s) {
    result_.status = s;
    stopped_ = true;
  }
  const Budget& budget_;
  SolveResult& result_;
  Stopwatch clock_;
  double last_record_us_ = 0;
  double slowest_iteration_us_ = 0;
  bool stopped_ = false;
};

}  // namespace mpc
