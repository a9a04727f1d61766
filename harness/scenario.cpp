#include "harness/scenario.h"

#include <algorithm>

namespace mpc {

namespace {
// The cycle time is i * timestep: the tolerance makes 2000 * 0.001 the start
// at 2 s whatever the rounding (as cycleAt does).
const double kTimeTolerance_s = 1e-9;

// The task at cycle or node time t after its start.
Eigen::Vector3d followed(const TaskConfig& task, double t) {
  return task.motion->position(t - task.start_s);
}
}  // namespace

bool trackingPhase(const TaskConfig& task, double t) {
  return t >= task.start_s - kTimeTolerance_s;
}

Eigen::Vector3d targetAt(const TaskConfig& task, double t) {
  return trackingPhase(task, t) ? followed(task, t) : task.motion->position(0);
}

void setNodeTargets(Ocp& ocp, const TaskConfig& task, double t) {
  const CostWeights& w = ocp.settings().weights;
  const int N = ocp.horizon();
  auto weight = [&](int k, bool tracking) {
    if (k < N) return tracking ? w.ee_tracking : w.ee_reaching;
    return tracking ? w.ee_tracking_terminal : *w.ee_reaching_terminal;
  };
  for (int k = 0; k <= N; ++k) {
    if (task.schedule == Schedule::PerNode) {
      const double t_k = t + k * ocp.dt();
      ocp.setTarget(k, targetAt(task, t_k));
      ocp.setTrackingWeight(k, weight(k, trackingPhase(task, t_k)));
      continue;
    }
    const bool tracking = trackingPhase(task, t);
    ocp.setTarget(k, tracking ? followed(task, t + std::min(k, N - 1) * ocp.dt())
                              : task.motion->position(0));
    ocp.setTrackingWeight(k, weight(k, tracking));
  }
}

double runningTrackingWeight(const CostWeights& weights, const TaskConfig& task, double t) {
  return trackingPhase(task, t) ? weights.ee_tracking : weights.ee_reaching;
}

Eigen::Vector3d pushForceAt(const DisturbanceConfig& disturbance, double t) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const Push& p : disturbance.pushes)
    if (t >= p.start_s && t < p.start_s + p.duration_s) f += p.force_n;
  return f;
}

}  // namespace mpc
