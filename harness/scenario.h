// The scenarios as functions of time: the circle the end-effector tracks, the
// authors' weight schedule around its start, and the pushes on the
// disturbance body.
#pragma once

#include <Eigen/Core>

#include "harness/config.h"

namespace mpc {

// The task's phase at cycle time t: reaching the circle's start point
// (center_m) before task.start_s, tracking the circle from then on.
bool trackingPhase(const TaskConfig& task, double t);

// The target the end effector is scored against at t: center_m before the
// start, then the circle.
Eigen::Vector3d targetAt(const TaskConfig& task, double t);

// Every node's target and tracking weight at cycle time t, by task.schedule.
// Authors: the phase is the cycle's (t), not the nodes':
//   reaching: every node targets center_m, running nodes with weight
//     ee_reaching, the terminal node ee_reaching_terminal;
//   tracking: running node k targets the circle at t + k dt with weight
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
