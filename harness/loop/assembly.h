// What a run is built from beside its settings: the OCP's model, its dynamics
// provider and the plant's model, made from a Config by one function.
//
// They are apart from the Config because they are runtime objects, not
// settings: a Config is plain data that parses, checks, echoes and is copied
// and edited (a pilot's budget, a reference run without pushes, a test's
// tweak), and assembling after the edit is what keeps the models in step
// with what the settings say. Reading a config loads the models too, to check
// keys against them (harness/app/config.cpp), but returns none of them: handed
// out beside the Config they would be a second way to get a run's objects,
// one that goes stale when the Config is edited. The price is compiling the
// model files twice per run (milliseconds, against a run's seconds).
#pragma once

#include <memory>

#include "harness/loop/settings.h"
#include "problems/dynamics.h"

namespace mpc {

struct Assembly {
  std::shared_ptr<const ArmModel> arm;               // the OCP's: model, masses scaled
  std::shared_ptr<const DynamicsProvider> dynamics;  // provider over arm
  std::shared_ptr<const ArmModel> plant_arm;         // the simulated one: plant.model, edited
};

// The models of config.model and config.plant.model with the plant's edits
// (payload, friction, damping, armature, timestep) and the OCP's
// (ocp_mass_scale, timestep), and config.provider over the OCP's. Unedited,
// the plant shares the OCP's model. Throws what ArmModel::load and the
// provider throw; a Config that parsed assembles.
//
// What runs a config takes an assembly of it beside it; the loops hand the
// same one to the variants they derive (an equal_compute pilot, the reference
// run without pushes, another solver), which change no key it is made from.
Assembly assemble(const Config& config);

}  // namespace mpc
