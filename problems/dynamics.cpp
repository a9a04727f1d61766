#include "problems/dynamics.h"

#include <stdexcept>

#include "problems/analytic.h"
#include "problems/mujoco_fd.h"

namespace mpc {

DynamicsData::DynamicsData(int nv)
    : x_next(Vec::Zero(2 * nv)),
      fx(Mat::Zero(2 * nv, 2 * nv)),
      fu(Mat::Zero(2 * nv, nv)),
      ee_pos(Eigen::Vector3d::Zero()),
      ee_jac(Matrix3X::Zero(3, nv)),
      gravity(Vec::Zero(nv)),
      gravity_dq(Mat::Zero(nv, nv)) {}

std::unique_ptr<DynamicsProvider> makeDynamicsProvider(const std::string& name,
                                                       std::shared_ptr<const ArmModel> model) {
  if (name == "analytic") return std::make_unique<AnalyticDynamics>(std::move(model));
  if (name == "mujoco-fd") return std::make_unique<MujocoFdDynamics>(std::move(model));
  throw std::invalid_argument("unknown dynamics provider '" + name +
                              "' (valid: analytic, mujoco-fd)");
}

}  // namespace mpc
