#include "harness/loop/tasks/figure_eight.h"

#include <cmath>

#include "problems/keys.h"

namespace mpc {

FigureEightTask::FigureEightTask(const Eigen::Vector3d& start_m, double size_m, double period_s,
                                 const Eigen::Vector3d& normal)
    : start_m_(start_m),
      size_m_(size_m),
      period_s_(period_s),
      normal_(normal),
      basis_(planeBasis(normal)) {}

Eigen::Vector3d FigureEightTask::position(double s) const {
  const double phi = 2 * M_PI * s / period_s_;
  return start_m_ + (size_m_ * std::sin(phi)) * basis_.across +
         (0.5 * size_m_ * std::sin(2 * phi)) * basis_.up;
}

nlohmann::json FigureEightTask::keys() const {
  return {{"center_m", {start_m_.x(), start_m_.y(), start_m_.z()}},
          {"size_m", size_m_},
          {"period_s", period_s_},
          {"normal", {normal_.x(), normal_.y(), normal_.z()}}};
}

std::unique_ptr<Task> parseFigureEightTask(Params& p, const std::string& /*base_dir*/) {
  keys::require(p, "center_m");
  const Eigen::Vector3d start = keys::vector(p, "center_m", Vec(), 3);
  const double size = p.number("size_m", 0.1, 0, 10);
  const double period = keys::positive(p, "period_s", 4.0, 3600);
  const Eigen::Vector3d normal = keys::vector(p, "normal", Eigen::Vector3d::UnitX(), 3);
  try {
    return std::make_unique<FigureEightTask>(start, size, period, normal);
  } catch (const std::invalid_argument& e) {
    keys::fail(p.keyPath("normal"), e.what());
  }
}

}  // namespace mpc
