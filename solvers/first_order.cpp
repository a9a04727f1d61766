#include "solvers/first_order.h"

namespace mpc {

double timedRollout(const Ocp& ocp, OcpData& d, const std::vector<Vec>& us, std::vector<Vec>& xs,
                    SolveTimes& t) {
  Stopwatch clock;
  const double cost = ocp.rollout(d, us, xs);
  t.rollout_us += clock.us();
  return cost;
}

double timedGradient(const Ocp& ocp, OcpData& d, const std::vector<Vec>& xs,
                     const std::vector<Vec>& us, std::vector<Vec>& grad, SolveTimes& t,
                     ObjectiveExtension* extension) {
  Stopwatch clock;
  const double norm = ocp.gradient(d, xs, us, grad, extension);
  t.derivatives_us += clock.us();
  return norm;
}

void resizeControls(const Ocp& ocp, std::vector<Vec>& v) {
  if (static_cast<int>(v.size()) == ocp.horizon() && (v.empty() || v[0].size() == ocp.nu()))
    return;
  v.assign(ocp.horizon(), Vec::Zero(ocp.nu()));
}

}  // namespace mpc
