#include "harness/loop/tasks/circle.h"

#include <cmath>

#include "problems/keys.h"

namespace mpc {

CircleTask::CircleTask(const Eigen::Vector3d& start_m, double radius_m, double omega_rad_s,
                       const Eigen::Vector3d& normal)
    : start_m_(start_m),
      radius_m_(radius_m),
      omega_rad_s_(omega_rad_s),
      normal_(normal),
      basis_(planeBasis(normal)),
      paper_plane_(basis_.across == Eigen::Vector3d::UnitY() &&
                   basis_.up == Eigen::Vector3d::UnitZ()) {}

Eigen::Vector3d CircleTask::position(double s) const {
  const double phase = omega_rad_s_ * s;
  // In the paper's plane, the paper's expression itself: the compiler fuses
  // r sin(w s) into the addition (FMA), which the general form, its products
  // rounded first, does not, and the reference results are this one's to the
  // last bit.
  if (paper_plane_)
    return start_m_ + Eigen::Vector3d(0, radius_m_ * std::sin(phase),
                                      radius_m_ * (1 - std::cos(phase)));
  return start_m_ + (radius_m_ * std::sin(phase)) * basis_.across +
         (radius_m_ * (1 - std::cos(phase))) * basis_.up;
}

nlohmann::json CircleTask::keys() const {
  return {{"center_m", {start_m_.x(), start_m_.y(), start_m_.z()}},
          {"radius_m", radius_m_},
          {"omega_rad_s", omega_rad_s_},
          {"normal", {normal_.x(), normal_.y(), normal_.z()}}};
}

std::unique_ptr<Task> parseCircleTask(Params& p, const std::string& /*base_dir*/) {
  keys::require(p, "center_m");
  const Eigen::Vector3d start = keys::vector(p, "center_m", Vec(), 3);
  const double radius = p.number("radius_m", 0.15, 0, 10);
  const double omega = p.number("omega_rad_s", 2.0, -1000, 1000);
  const Eigen::Vector3d normal = keys::vector(p, "normal", Eigen::Vector3d::UnitX(), 3);
  try {
    return std::make_unique<CircleTask>(start, radius, omega, normal);
  } catch (const std::invalid_argument& e) {
    keys::fail(p.keyPath("normal"), e.what());
  }
}

}  // namespace mpc
