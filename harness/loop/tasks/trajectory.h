// A trajectory from a CSV file: a header `t,x,y,z` or `t,x,y,z,qw,qx,qy,qz`,
// then one sample a line: t seconds after the task's start (>= 0, strictly
// increasing), the position in metres (world frame) and optionally the
// orientation as a unit quaternion (w first). Lines starting with # and empty
// lines are skipped. Between samples the position is interpolated linearly
// and the orientation by slerp; before the first sample the target holds it,
// after the last one too.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "harness/loop/tasks/task.h"
#include "problems/params.h"

namespace mpc {

struct TrajectorySample {
  double t_s = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

// The samples of a trajectory file. Throws std::invalid_argument, one line
// naming the file, and for a bad line its number and column: "FILE: line 7,
// column qx: not a number (got 'abc')".
struct TrajectoryFile {
  std::vector<TrajectorySample> samples;
  bool has_orientation = false;
};
TrajectoryFile readTrajectoryFile(const std::string& path);

class TrajectoryTask : public Task {
 public:
  // path: the file it came from (keys() names it).
  TrajectoryTask(std::string path, TrajectoryFile file);
  Eigen::Vector3d position(double s) const override;
  bool hasOrientation() const override { return file_.has_orientation; }
  Eigen::Quaterniond orientation(double s) const override;
  nlohmann::json keys() const override;

 private:
  // The sample at or before s and the fraction of the way to the next one
  // (0 before the first sample and from the last one on).
  size_t segment(double s, double& fraction) const;
  std::string path_;
  TrajectoryFile file_;
};

// The key `file`: the CSV's path, relative to the config file's directory.
std::unique_ptr<Task> parseTrajectoryTask(Params& keys, const std::string& base_dir);

}  // namespace mpc
