#include "harness/loop/tasks/waypoints.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "problems/keys.h"

namespace mpc {

WaypointsTask::WaypointsTask(std::vector<Waypoint> waypoints) : waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) throw std::invalid_argument("needs at least one waypoint");
  for (size_t i = 1; i < waypoints_.size(); ++i)
    if (!(waypoints_[i].time_s > waypoints_[i - 1].time_s))
      throw std::invalid_argument("waypoint times must increase strictly");
}

Eigen::Vector3d WaypointsTask::position(double s) const {
  // The first waypoint after s: the segment ends there.
  const auto next = std::upper_bound(waypoints_.begin(), waypoints_.end(), s,
                                     [](double t, const Waypoint& w) { return t < w.time_s; });
  if (next == waypoints_.begin()) return waypoints_.front().position_m;
  if (next == waypoints_.end()) return waypoints_.back().position_m;
  const Waypoint& from = *(next - 1);
  const double tau = (s - from.time_s) / (next->time_s - from.time_s);
  const double blend = tau * tau * tau * (10 + tau * (-15 + 6 * tau));
  return from.position_m + blend * (next->position_m - from.position_m);
}

nlohmann::json WaypointsTask::keys() const {
  nlohmann::json list = nlohmann::json::array();
  for (const Waypoint& w : waypoints_)
    list.push_back({{"time_s", w.time_s},
                    {"position_m", {w.position_m.x(), w.position_m.y(), w.position_m.z()}}});
  return {{"waypoints", list}};
}

std::unique_ptr<Task> parseWaypointsTask(Params& p, const std::string& /*base_dir*/) {
  keys::require(p, "waypoints");
  const nlohmann::json& list = p.raw("waypoints");
  if (!list.is_array() || list.empty())
    keys::fail(p.keyPath("waypoints"),
               "must be a non-empty array of {time_s, position_m} (got " + list.dump() + ")");
  std::vector<Waypoint> waypoints;
  for (size_t i = 0; i < list.size(); ++i) {
    Params w(list[i], p.keyPath("waypoints") + "[" + std::to_string(i) + "]");
    Waypoint point;
    keys::require(w, "time_s");
    keys::require(w, "position_m");
    point.time_s = w.number("time_s", 0, 0, std::numeric_limits<double>::max());
    if (i > 0 && !(point.time_s > waypoints.back().time_s))
      keys::fail(w.keyPath("time_s"), "must be > the previous waypoint's " +
                                          keys::show(waypoints.back().time_s) + " s (got " +
                                          keys::show(point.time_s) + ")");
    point.position_m = keys::vector(w, "position_m", Vec(), 3);
    w.finish();
    waypoints.push_back(point);
  }
  return std::make_unique<WaypointsTask>(std::move(waypoints));
}

}  // namespace mpc
