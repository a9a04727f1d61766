#include "solvers/first_order.h"

namespace mpc {

double timedRollout(Ocp& ocp, const std::vector<Vec>& us, std::vector<Vec>& xs, SolveTimes& t) {
  Stopwatch clock;
  const double cost = ocp.rollout(us, xs);
  t.rollout_us += clock.us();
  return cost;
}

double timedGradient(Ocp& ocp, const std::vector<Vec>& xs, const std::vector<Vec>& us,
                     std::vector<Vec>& grad, SolveTimes& t, const ObjectiveExtension* extension) {
  Stopwatch clock;
  const double norm = ocp.gradient(xs, us, grad, extension);
  t.derivatives_us += clock.us();
  return norm;
}

void resizeControls(const Ocp& ocp, std::vector<Vec>& v) {
  if (static_cast<int>(v.size()) == ocp.horizon() && (v.empty() || v[0].size() == ocp.nu()))
    return;
  v.assign(ocp.horizon(), Vec::Zero(ocp.nu()));
}

}  // namespace mpc
