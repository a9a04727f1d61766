#include "harness/loop/tasks/registry.h"

#include "harness/loop/tasks/circle.h"
#include "harness/loop/tasks/figure_eight.h"
#include "harness/loop/tasks/trajectory.h"
#include "harness/loop/tasks/waypoints.h"

namespace mpc {

const Registry<TaskType>& taskTypes() {
  static const Registry<TaskType> table("task type", {
                                                         {"circle", parseCircleTask},
                                                         {"figure_eight", parseFigureEightTask},
                                                         {"waypoints", parseWaypointsTask},
                                                         {"trajectory", parseTrajectoryTask},
                                                     });
  return table;
}

std::vector<std::string> taskTypeNames() { return taskTypes().names(); }

std::unique_ptr<Task> makeTask(const std::string& type, Params& keys,
                               const std::string& base_dir) {
  return taskTypes().at(type).parse(keys, base_dir);
}

}  // namespace mpc
