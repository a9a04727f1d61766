// The scenarios as functions of time: the task the end-effector follows
// (harness/loop/tasks/), the authors' weight schedule around its start, and the
// pushes on the disturbance body.
#pragma once

#include <Eigen/Core>

#include "harness/loop/settings.h"

namespace mpc {

// The task's phase at cycle time t: reaching the task's start point
// (motion->position(0)) before task.start_s, following the task from then on.
bool trackingPhase(const TaskConfig& task, double t);

// The target the end effector is scored against at t: the start point before
// the start, then the task at t - start_s.
Eigen::Vector3d targetAt(const TaskConfig& task, double t);

// Every node's target and tracking weight at cycle time t, by task.schedule,
// in the OCP's first ee_position term (the tracking term; none: no targets),
// and, for a task with orientations, every node's reference in its first
// ee_orientation term. Authors: the phase is the cycle's (t), not the nodes':
//   reaching: every node targets the start point, running nodes with the
//     term's reaching_weight, the terminal node its reaching_terminal_weight;
//   tracking: running node k targets the task at t + k dt with the term's
//     weight, the terminal node running node N-1's target with its
//     terminal_weight.
// PerNode: node k (terminal: k = N) takes targetAt(t + k dt) and the weight of
// its kind in the phase of that time.
void setNodeTargets(Ocp& ocp, const TaskConfig& task, double t);

// The sum of the forces of the pushes acting at t (each on [start_s, start_s + duration_s)).
Eigen::Vector3d pushForceAt(const DisturbanceConfig& disturbance, double t);

}  // namespace mpc
