// Point-to-point reaching through waypoints: at time t_i (after the task's
// start) the target is at p_i, and between two waypoints it moves on the
// straight line with the minimum-jerk time law
//   p(s) = p_i + (p_{i+1} - p_i) (10 tau^3 - 15 tau^4 + 6 tau^5),
//   tau = (s - t_i) / (t_{i+1} - t_i),
// which starts and stops at rest (zero velocity and acceleration at every
// waypoint). Before the first waypoint's time the target holds p_0, after the
// last one its position.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "harness/loop/tasks/task.h"
#include "problems/params.h"

namespace mpc {

struct Waypoint {
  double time_s = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
};

class WaypointsTask : public Task {
 public:
  // Throws std::invalid_argument on an empty list or times not strictly increasing.
  explicit WaypointsTask(std::vector<Waypoint> waypoints);
  Eigen::Vector3d position(double s) const override;
  nlohmann::json keys() const override;

 private:
  std::vector<Waypoint> waypoints_;
};

// The key `waypoints`: an array of {time_s, position_m}, times >= 0 and
// strictly increasing.
std::unique_ptr<Task> parseWaypointsTask(Params& keys, const std::string& base_dir);

}  // namespace mpc
