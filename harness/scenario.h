// The scenarios as functions of time: the task the end-effector follows
// (harness/tasks/), the authors' weight schedule around its start, and the
// pushes on the disturbance body.
#pragma once

#include <Eigen/Core>

#include "harness/config.h"

namespace mpc {

// The task's phase at cycle time t: reaching the task's start point
// (motion->position(0)) before task.start_s, following the task from then on.
bool trackingPhase(const TaskConfig& task, double t);

// The target the end effector is scored against at t: the start point before
// the start, then the task at t - start_s.
Eigen::Vector3d targetAt(const TaskConfig& task, double t);

// Every node's target and tracking weight at cycle time t, by task.schedule.
// Authors: the phase is the cycle's (t), not the nodes':
//   reaching: every node targets the start point, running nodes with weight
//     ee_reaching, the terminal node ee_reaching_terminal;
//   tracking: running node k targets the task at t + k dt with weight
//     ee_tracking, the terminal node running node N-1's target with weight
//     ee_tracking_terminal.
// PerNode: node k (terminal: k = N) takes targetAt(t + k dt) and the weight of
// its kind in the phase of that time.
void setNodeTargets(Ocp& ocp, const TaskConfig& task, double t);

// The running tracking weight at cycle time t (the cost the metrics report).
double runningTrackingWeight(const CostWeights& weights, const TaskConfig& task, double t);

// The sum of the forces of the pushes acting at t (each on [start_s, start_s + duration_s)).
Eigen::Vector3d pushForceAt(const DisturbanceConfig& disturbance, double t);

}  // namespace mpc
