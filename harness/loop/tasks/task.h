// A task: where the end effector should be (and, optionally, how it should be
// oriented) s seconds after the task's start. The harness's schedule
// (harness/loop/scenario.h) holds the start point position(0) before the start and
// samples the task per node after it; a task type is a file pair here and a
// line in registry.cpp, with its own keys (configs/README.md, "Tasks").
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace mpc {

class Task {
 public:
  virtual ~Task() = default;
  // The target position, world frame, at s >= 0 seconds after the start.
  // Called per node and cycle: it must not allocate.
  virtual Eigen::Vector3d position(double s) const = 0;
  // Whether the task prescribes orientations (a trajectory file with quaternions).
  virtual bool hasOrientation() const { return false; }
  // The target orientation at s (world frame, unit); identity for tasks without.
  virtual Eigen::Quaterniond orientation(double /*s*/) const {
    return Eigen::Quaterniond::Identity();
  }
  // The task's own keys, every default filled in: parsed back, the same task.
  virtual nlohmann::json keys() const = 0;
};

// Two unit vectors spanning the plane with the given normal: `across`, the
// direction a circle and a figure eight start along, and `up`, towards the
// circle's centre. `up` is world z made orthogonal to the normal (world x when
// the normal is along z), `across` = up x normal. For the normal x: across y,
// up z, exactly.
struct PlaneBasis {
  Eigen::Vector3d across, up;
};
// Throws std::invalid_argument when the normal is zero or not finite.
PlaneBasis planeBasis(const Eigen::Vector3d& normal);

}  // namespace mpc
