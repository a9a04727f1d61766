// The scenarios as functions of time: the circle the end-effector tracks and
// the pushes on the disturbance body.
#pragma once

#include <Eigen/Core>

#include "harness/config.h"

namespace mpc {

// The target at time t; before task.start_s it is the circle's start point
// (center_m) and inactive: the OCP then regularises only.
struct Target {
  Eigen::Vector3d p;
  bool active;
};
Target targetAt(const TaskConfig& task, double t);

// Node k of the horizon gets the target at t + k dt.
void setNodeTargets(Ocp& ocp, const TaskConfig& task, double t);

// The sum of the forces of the pushes acting at t (each on [start_s, start_s + duration_s)).
Eigen::Vector3d pushForceAt(const DisturbanceConfig& disturbance, double t);

}  // namespace mpc
