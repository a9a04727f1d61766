#include "solvers/solver.h"

namespace mpc {

const char* toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::Converged: return "converged";
    case SolveStatus::MaxIterations: return "max_iterations";
    case SolveStatus::WallClock: return "wall_clock";
    case SolveStatus::Diverged: return "diverged";
    case SolveStatus::Failed: return "failed";
  }
  return "unknown";
}

Trajectory Trajectory::constant(const Ocp& ocp, const Vec& u) {
  Trajectory t;
  t.xs.assign(ocp.horizon() + 1, ocp.initialState());
  t.us.assign(ocp.horizon(), u);
  return t;
}

const std::vector<Mat>& Solver::feedbackGains() const {
  static const std::vector<Mat> none;
  return none;
}

}  // namespace mpc
