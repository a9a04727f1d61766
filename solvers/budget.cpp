#include "solvers/budget.h"

#include <algorithm>

namespace mpc {

BudgetTracker::BudgetTracker(const Budget& budget, SolveResult& result)
    : budget_(budget), result_(result) {
  // A fresh result in the storage of the last one: the trace keeps its
  // capacity, so a solver reusing its result allocates once, for its longest
  // budget.
  std::vector<IterationRecord> trace = std::move(result_.trace);
  trace.clear();
  trace.reserve(std::max(budget.iterations, 0));
  result_ = SolveResult{};
  result_.trace = std::move(trace);
}

bool BudgetTracker::mayStart() {
  if (stopped_) return false;
  if (result_.iterations >= budget_.iterations) {
    result_.status = SolveStatus::MaxIterations;
    return false;
  }
  if (budget_.wall_us > 0 && result_.iterations > 0 &&
      clock_.us() + slowest_iteration_us_ > budget_.wall_us) {
    result_.status = SolveStatus::WallClock;
    return false;
  }
  return true;
}

bool BudgetTracker::converged(double grad_norm) {
  if (budget_.tolerance > 0 && grad_norm <= budget_.tolerance) stop(SolveStatus::Converged);
  return result_.status == SolveStatus::Converged;
}

void BudgetTracker::record(double cost, double grad_norm) {
  const double now = clock_.us();
  slowest_iteration_us_ = std::max(slowest_iteration_us_, now - last_record_us_);
  last_record_us_ = now;
  result_.trace.push_back({cost, grad_norm, now});
  ++result_.iterations;
}

void BudgetTracker::finish(double cost, double grad_norm) {
  result_.cost = cost;
  result_.grad_norm = grad_norm;
  result_.elapsed_us = clock_.us();
}

}  // namespace mpc
