// The paper's circle, in any plane: from the start point p0 (the key
// `center_m`, the authors' p_des) along `across`, its centre r `up` from p0,
//   p(s) = p0 + r sin(w s) across + r (1 - cos(w s)) up.
// With the default normal x this is the paper's
//   p0 + (0, r sin(w s), r (1 - cos(w s))), computed as the paper's code
// computes it, so bit for bit.
#pragma once

#include <memory>
#include <string>

#include "harness/loop/tasks/task.h"
#include "problems/params.h"

namespace mpc {

class CircleTask : public Task {
 public:
  // Throws std::invalid_argument on a zero normal.
  CircleTask(const Eigen::Vector3d& start_m, double radius_m, double omega_rad_s,
             const Eigen::Vector3d& normal);
  Eigen::Vector3d position(double s) const override;
  nlohmann::json keys() const override;
  // The circle's centre (not the key `center_m`, which is its start point).
  Eigen::Vector3d centre() const { return start_m_ + radius_m_ * basis_.up; }

 private:
  Eigen::Vector3d start_m_;
  double radius_m_, omega_rad_s_;
  Eigen::Vector3d normal_;  // as given (keys() writes it back unchanged)
  PlaneBasis basis_;
  bool paper_plane_;  // normal x: across y, up z
};

// The keys center_m, radius_m, omega_rad_s, normal of the task object.
std::unique_ptr<Task> parseCircleTask(Params& keys, const std::string& base_dir);

}  // namespace mpc
