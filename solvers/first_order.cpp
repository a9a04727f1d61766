#include "solvers/first_order.h"

#include <cmath>

namespace mpc {

double timedRollout(Ocp& ocp, const std::vector<Vec>& us, std::vector<Vec>& xs, SolveTimes& t) {
  Stopwatch clock;
  const double cost = ocp.rollout(us, xs);
  t.rollout_us += clock.us();
  return cost;
}

double timedGradient(Ocp& ocp, const std::vector<Vec>& xs, const std::vector<Vec>& us,
                     std::vector<Vec>& grad, SolveTimes& t) {
  Stopwatch clock;
  ocp.calcDiff(xs, us, false);
  t.derivatives_us += clock.lap();
  ocp.gradient(grad);
  double squared = 0;
  for (const Vec& g : grad) squared += g.squaredNorm();
  t.algebra_us += clock.us();
  return std::sqrt(squared);
}

void resizeControls(const Ocp& ocp, std::vector<Vec>& v) {
  if (static_cast<int>(v.size()) == ocp.horizon() && (v.empty() || v[0].size() == ocp.nu()))
    return;
  v.assign(ocp.horizon(), Vec::Zero(ocp.nu()));
}

}  // namespace mpc
