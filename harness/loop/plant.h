// The plant's departures from the OCP's view of it (configs/README.md,
// "plant"): the edits that make its MuJoCo model, and the sensing and
// actuation between it and the controller.
#pragma once

#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "harness/loop/settings.h"

namespace mpc {

// A copy of base with edit applied to its mjModel, and the constants the
// compiler derives from masses and damping (subtree masses, the constraint
// solver's inverse weights) recomputed by mj_setConst; checked as
// ArmModel::load checks a file. Throws std::runtime_error naming base's file.
std::shared_ptr<const ArmModel> editedArm(const ArmModel& base,
                                          const std::function<void(mjModel*)>& edit);

// Adds a point mass at offset_m (in the body's frame) to body: its mass, its
// centre of mass, and its inertia about the new centre (parallel axes) in its
// new principal axes, as the compiler makes them from an XML inertial.
void addPointMass(mjModel* m, int body, double mass_kg, const Eigen::Vector3d& offset_m);

// Every body's mass and inertia times factor (the centres of mass stay).
void scaleMasses(mjModel* m, double factor);

// The value pushed `delay` pushes before this one; `fill` until there is one.
// Preallocated: push() copies into its slots and never allocates.
class DelayLine {
 public:
  DelayLine(int delay, const Vec& fill) : slots_(static_cast<size_t>(delay) + 1, fill) {}
  const Vec& push(const Vec& value);

 private:
  std::vector<Vec> slots_;
  size_t next_ = 0;
};

// What the controller reads of the plant's state x = (q, v): the state of
// plant.measurement_delay_cycles cycles before (x0, the arm at rest where it
// starts, before the run has one), plus Gaussian noise of q_noise_std on q and
// v_noise_std on v from a stream seeded by plant.seed.
class Sensor {
 public:
  Sensor(const PlantConfig& plant, const Vec& x0);
  const Vec& measure(const Vec& x);

 private:
  DelayLine delay_;
  double q_std_, v_std_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  Vec measured_;
};

// What the plant receives of the controller's torques: the command of
// plant.torque_delay_cycles cycles before (`fill` before the first one),
// plus Gaussian noise of torque_noise_std from a stream of its own, clamped
// to the motors' limits.
class Actuator {
 public:
  Actuator(const PlantConfig& plant, const Vec& fill, const Vec& lower, const Vec& upper);
  const Vec& apply(const Vec& command);

 private:
  DelayLine delay_;
  double std_;
  Vec lower_, upper_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  Vec applied_;
};

}  // namespace mpc
