#include "harness/loop/assembly.h"

#include "harness/loop/plant.h"

namespace mpc {

namespace {

// The plant's edits, and the OCP model's (ocp_mass_scale), before the
// provider is made over the OCP's. Unedited, the plant shares the model it
// was loaded as.
void editModels(const PlantConfig& plant, Assembly& a) {
  const int nv = a.arm->nv();
  const bool retimed = plant.timestep_s != a.arm->mj()->opt.timestep;
  const bool edited = retimed || plant.payload_kg > 0 || (plant.frictionloss.array() > 0).any() ||
                      (plant.damping.array() > 0).any() || (plant.armature.array() > 0).any();
  if (edited) {
    const std::shared_ptr<const ArmModel> base = a.plant_arm;
    const int body = base->mj()->site_bodyid[base->eeSite()];
    a.plant_arm = editedArm(*base, [&](mjModel* m) {
      m->opt.timestep = plant.timestep_s;
      if (plant.payload_kg > 0) addPointMass(m, body, plant.payload_kg, plant.payload_offset_m);
      for (int k = 0; k < nv; ++k) {
        m->dof_frictionloss[k] += plant.frictionloss[k];
        m->dof_damping[k] += plant.damping[k];
        m->dof_armature[k] += plant.armature[k];
      }
    });
  }
  if (plant.ocp_mass_scale != 1 || retimed)
    a.arm = editedArm(*a.arm, [&](mjModel* m) {
      m->opt.timestep = plant.timestep_s;
      if (plant.ocp_mass_scale != 1) scaleMasses(m, plant.ocp_mass_scale);
    });
}

}  // namespace

Assembly assemble(const Config& c) {
  Assembly a;
  a.arm = ArmModel::load(c.model, c.ee_site);
  a.plant_arm = c.plant.model == c.model ? a.arm : ArmModel::load(c.plant.model, c.ee_site);
  editModels(c.plant, a);
  a.dynamics = makeDynamicsProvider(c.provider, a.arm);
  return a;
}

}  // namespace mpc
