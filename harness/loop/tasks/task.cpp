#include "harness/loop/tasks/task.h"

#include <cmath>
#include <stdexcept>

namespace mpc {

PlaneBasis planeBasis(const Eigen::Vector3d& normal) {
  const double length = normal.norm();
  if (!(length > 0 && std::isfinite(length)))
    throw std::invalid_argument("must be a non-zero, finite vector");
  const Eigen::Vector3d n = normal / length;
  // World z, or world x when the plane is horizontal (its normal within 1e-6 rad of z).
  Eigen::Vector3d reference = Eigen::Vector3d::UnitZ();
  if (std::abs(n.z()) > 1 - 1e-12) reference = Eigen::Vector3d::UnitX();
  PlaneBasis b;
  b.up = (reference - reference.dot(n) * n).normalized();
  b.across = b.up.cross(n);
  return b;
}

}  // namespace mpc
