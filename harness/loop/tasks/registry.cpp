#include "harness/loop/tasks/registry.h"

#include "harness/loop/tasks/circle.h"
#include "harness/loop/tasks/figure_eight.h"
#include "harness/loop/tasks/trajectory.h"
#include "harness/loop/tasks/waypoints.h"

namespace mpc {

const Registry<TaskType>& taskTypes() {
  static const Registry<TaskType> table(
      "task type",
      {{"circle",
        parseCircleTask,
        {{"center_m", "model's", "m",
          "the circle's start point p0 (the authors' p_des: not the circle's centre, which is p0 "
          "+ r up)."},
         {"radius_m", "model's; else `0.15`", "m", "r, in [0, 10]."},
         {"omega_rad_s", "model's; else `2.0`", "rad/s",
          "w, in [-1000, 1000]; the period is 2 pi / w."},
         {"normal", "model's; else `[1, 0, 0]`", "",
          "the plane's normal. p(s) = p0 + r sin(w s) across + r (1 - cos(w s)) up: with the "
          "normal x the paper's p0 + (0, r sin(w s), r (1 - cos(w s))), exactly."}}},
       {"figure_eight",
        parseFigureEightTask,
        {{"center_m", "model's", "m", "p0, the start point, where the two lobes cross."},
         {"size_m", "model's; else `0.1`", "m",
          "a, in [0, 10]: the eight is 2a wide (along across) and a high (along up)."},
         {"period_s", "model's; else `4.0`", "s", "T, in (0, 3600]: one period runs both lobes."},
         {"normal", "model's; else `[1, 0, 0]`", "",
          "the plane's normal. p(s) = p0 + a sin(phi) across + (a/2) sin(2 phi) up, phi = 2 pi "
          "s / T: the lemniscate of Gerono, a^2 y^2 = x^2 (a^2 - x^2) in the plane."}}},
       {"waypoints",
        parseWaypointsTask,
        {{"waypoints", "model's", "",
          "a non-empty array of `{time_s, position_m}`: at `time_s` (>= 0, strictly increasing) "
          "after the start the target is at `position_m`. Between two waypoints it moves on the "
          "straight line by the minimum-jerk law p_i + (p_{i+1} - p_i)(10 tau^3 - 15 tau^4 + 6 "
          "tau^5), tau = (s - t_i) / (t_{i+1} - t_i): at rest (zero velocity and acceleration) "
          "at every waypoint. It holds the first before the first time and the last after the "
          "last."}}},
       {"trajectory",
        parseTrajectoryTask,
        {{"file", "(required)", "path",
          "a CSV file, relative to the config file's directory (absolute in the metrics): a "
          "header `t,x,y,z` or `t,x,y,z,qw,qx,qy,qz`, then a sample a line: t (s after the "
          "start, >= 0, strictly increasing), the position, and optionally the orientation as a "
          "unit quaternion, w first (within 1e-3 of unit; normalised). Lines starting with `#` "
          "and empty lines are skipped. The position is interpolated linearly, the orientation "
          "by slerp (the shorter way); before the first sample and after the last the target "
          "holds it. A malformed file is bad input naming the file, the line and the column: "
          "`task.file: FILE: line 7, column qx: not a finite number (got 'abc')`. The "
          "orientations are the orientation term's references node by node, on the positions' "
          "clock (`ocp.weights.ee_orientation` > 0 tracks them; they replace "
          "`ocp.ee_orientation_ref`)."}}}});
  return table;
}

std::string taskTypeTable() {
  std::string table = "| type | key | default | unit | meaning |\n|---|---|---|---|---|\n";
  for (const TaskType& t : taskTypes().entries())
    for (size_t i = 0; i < t.keys.size(); ++i) {
      const KeyDoc& k = t.keys[i];
      table += markdownRow({i == 0 ? "`" + std::string(t.name) + "`" : "",
                            "`" + std::string(k.key) + "`", k.default_text, k.unit, k.meaning});
    }
  return table;
}

std::vector<std::string> taskTypeNames() { return taskTypes().names(); }

std::unique_ptr<Task> makeTask(const std::string& type, Params& keys,
                               const std::string& base_dir) {
  return taskTypes().at(type).parse(keys, base_dir);
}

}  // namespace mpc
