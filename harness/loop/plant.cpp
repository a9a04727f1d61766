#include "harness/loop/plant.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace mpc {

namespace {
using Eigen::Matrix3d;
using Eigen::Vector3d;

// The inertia of a point mass about a point at displacement d from it.
Matrix3d pointInertia(double mass, const Vector3d& d) {
  return mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
}
}  // namespace

std::shared_ptr<const ArmModel> editedArm(const ArmModel& base,
                                          const std::function<void(mjModel*)>& edit) {
  MjModelPtr copy(mj_copyModel(nullptr, base.mj()));
  edit(copy.get());
  MjDataPtr data(mj_makeData(copy.get()));
  mj_setConst(copy.get(), data.get());
  return ArmModel::fromModel(std::move(copy), base.path(),
                             mj_id2name(base.mj(), mjOBJ_SITE, base.eeSite()));
}

void addPointMass(mjModel* m, int body, double mass_kg, const Vector3d& offset_m) {
  const double mass = m->body_mass[body];
  const double total = mass + mass_kg;
  Eigen::Map<Vector3d> com(m->body_ipos + 3 * body);
  const Eigen::Quaterniond iquat(m->body_iquat[4 * body], m->body_iquat[4 * body + 1],
                                 m->body_iquat[4 * body + 2], m->body_iquat[4 * body + 3]);
  const Matrix3d axes = iquat.toRotationMatrix();
  const Vector3d new_com = (mass * com + mass_kg * offset_m) / total;
  // About the new centre, in the body's frame: the body's own inertia moved
  // by the shift of its centre, plus the point's.
  const Vector3d principal = Eigen::Map<const Vector3d>(m->body_inertia + 3 * body);
  const Matrix3d inertia = axes * principal.asDiagonal() * axes.transpose() +
                           pointInertia(mass, com - new_com) +
                           pointInertia(mass_kg, offset_m - new_com);
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> full = inertia;  // MuJoCo's layout
  mjtNum eigvec[9];
  mju_eig3(m->body_inertia + 3 * body, eigvec, m->body_iquat + 4 * body, full.data());
  com = new_com;
  m->body_mass[body] = total;
}

void scaleMasses(mjModel* m, double factor) {
  for (int b = 0; b < m->nbody; ++b) {
    m->body_mass[b] *= factor;
    for (int k = 0; k < 3; ++k) m->body_inertia[3 * b + k] *= factor;
  }
}

const Vec& DelayLine::push(const Vec& value) {
  slots_[next_] = value;
  next_ = (next_ + 1) % slots_.size();
  return slots_[next_];
}

// The two streams are seeded apart, so that switching one kind of noise on
// leaves the other's draws as they were.
Sensor::Sensor(const PlantConfig& plant, const Vec& x0)
    : delay_(plant.measurement_delay_cycles, x0),
      q_std_(plant.q_noise_std),
      v_std_(plant.v_noise_std),
      measured_(x0) {
  std::seed_seq seq{static_cast<unsigned>(plant.seed), 1u};
  rng_.seed(seq);
}

const Vec& Sensor::measure(const Vec& x) {
  measured_ = delay_.push(x);
  const int nv = static_cast<int>(x.size()) / 2;
  if (q_std_ > 0)
    for (int i = 0; i < nv; ++i) measured_[i] += q_std_ * normal_(rng_);
  if (v_std_ > 0)
    for (int i = nv; i < 2 * nv; ++i) measured_[i] += v_std_ * normal_(rng_);
  return measured_;
}

Actuator::Actuator(const PlantConfig& plant, const Vec& fill, const Vec& lower, const Vec& upper)
    : delay_(plant.torque_delay_cycles, fill),
      std_(plant.torque_noise_std),
      lower_(lower),
      upper_(upper),
      applied_(fill) {
  std::seed_seq seq{static_cast<unsigned>(plant.seed), 2u};
  rng_.seed(seq);
}

const Vec& Actuator::apply(const Vec& command) {
  applied_ = delay_.push(command);
  if (std_ > 0)
    for (int i = 0; i < applied_.size(); ++i)
      applied_[i] = std::clamp(applied_[i] + std_ * normal_(rng_), lower_[i], upper_[i]);
  return applied_;
}

}  // namespace mpc
