#include "harness/loop/scenario.h"

#include <algorithm>
#include <optional>

#include "problems/costs/ee_orientation.h"
#include "problems/costs/ee_position.h"

namespace mpc {

namespace {
// The cycle time is i * timestep: the tolerance makes 2000 * 0.001 the start
// at 2 s whatever the rounding (as cycleAt does).
const double kTimeTolerance_s = 1e-9;

// The task at cycle or node time t after its start.
Eigen::Vector3d followed(const TaskConfig& task, double t) {
  return task.motion->position(t - task.start_s);
}

// Node k's target time: its own (per_node), or, in the tracking phase of the
// authors' schedule, the cycle's plus k dt with the terminal node at N-1's;
// nullopt in the authors' reaching phase (every node at the start point).
std::optional<double> nodeTime(const Ocp& ocp, const TaskConfig& task, double t, int k) {
  if (task.schedule == Schedule::PerNode) return t + k * ocp.dt();
  if (!trackingPhase(task, t)) return std::nullopt;
  return t + std::min(k, ocp.horizon() - 1) * ocp.dt();
}
}  // namespace

bool trackingPhase(const TaskConfig& task, double t) {
  return t >= task.start_s - kTimeTolerance_s;
}

Eigen::Vector3d targetAt(const TaskConfig& task, double t) {
  return trackingPhase(task, t) ? followed(task, t) : task.motion->position(0);
}

void setNodeTargets(Ocp& ocp, const TaskConfig& task, double t) {
  const std::optional<Term<EePosition>> position = ocp.term<EePosition>();
  // A task with orientations (a trajectory file with quaternions) gives the
  // orientation term its references, on the same clock as the positions.
  const std::optional<Term<EeOrientation>> orientation =
      task.motion->hasOrientation() ? ocp.term<EeOrientation>() : std::nullopt;
  if (!position && !orientation) return;
  const int N = ocp.horizon();
  for (int k = 0; k <= N; ++k) {
    const std::optional<double> t_k = nodeTime(ocp, task, t, k);
    const bool tracking = t_k && trackingPhase(task, *t_k);
    if (position) {
      const Cost& term = ocp.costs()[position->index];
      ocp.termParams(*position, k).target = t_k ? targetAt(task, *t_k) : task.motion->position(0);
      ocp.setWeight(*position, k,
                    tracking ? term.weight(k == N)
                             : ocp.residual(*position).reachingWeight(k == N));
    }
    if (orientation)
      ocp.termParams(*orientation, k)
          .setReference(task.motion->orientation(tracking ? *t_k - task.start_s : 0.0));
  }
}

Eigen::Vector3d pushForceAt(const DisturbanceConfig& disturbance, double t) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const Push& p : disturbance.pushes)
    if (t >= p.start_s && t < p.start_s + p.duration_s) f += p.force_n;
  return f;
}

}  // namespace mpc
