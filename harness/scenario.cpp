#include "harness/scenario.h"

#include <cmath>

namespace mpc {

Target targetAt(const TaskConfig& task, double t) {
  if (t < task.start_s) return {task.center_m, false};
  const double phase = task.omega_rad_s * (t - task.start_s);
  return {task.center_m + Eigen::Vector3d(0, task.radius_m * std::sin(phase),
                                          task.radius_m * (1 - std::cos(phase))),
          true};
}

void setNodeTargets(Ocp& ocp, const TaskConfig& task, double t) {
  for (int k = 0; k <= ocp.horizon(); ++k) {
    const Target target = targetAt(task, t + k * ocp.dt());
    ocp.setTarget(k, target.p, target.active);
  }
}

Eigen::Vector3d pushForceAt(const DisturbanceConfig& disturbance, double t) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const Push& p : disturbance.pushes)
    if (t >= p.start_s && t < p.start_s + p.duration_s) f += p.force_n;
  return f;
}

}  // namespace mpc
