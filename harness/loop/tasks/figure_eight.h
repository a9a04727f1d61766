// A figure eight in a plane: the lemniscate of Gerono through the start point
// p0 (the key `center_m`, where the two lobes cross), a wide along `across`
// and a/2 along `up` (the plane's basis, harness/loop/tasks/task.h),
//   p(s) = p0 + a sin(phi) across + (a/2) sin(2 phi) up,  phi = 2 pi s / T,
// so that, in the plane, a^2 y^2 = x^2 (a^2 - x^2). Each half period runs one
// lobe, from p0 back to p0 (with the speed it started with: it does not stop).
#pragma once

#include <memory>
#include <string>

#include "harness/loop/tasks/task.h"
#include "problems/params.h"

namespace mpc {

class FigureEightTask : public Task {
 public:
  // Throws std::invalid_argument on a zero normal.
  FigureEightTask(const Eigen::Vector3d& start_m, double size_m, double period_s,
                  const Eigen::Vector3d& normal);
  Eigen::Vector3d position(double s) const override;
  nlohmann::json keys() const override;

 private:
  Eigen::Vector3d start_m_;
  double size_m_, period_s_;
  Eigen::Vector3d normal_;
  PlaneBasis basis_;
};

// The keys center_m, size_m, period_s, normal of the task object.
std::unique_ptr<Task> parseFigureEightTask(Params& keys, const std::string& base_dir);

}  // namespace mpc
