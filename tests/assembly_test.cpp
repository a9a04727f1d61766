// What a run is built from (harness/loop/assembly.h): made from the settings
// as they are when assemble() is called, so a Config edited after reading
// assembles as its settings say.
#include "harness/loop/assembly.h"

#include <gtest/gtest.h>

#include "harness_support.h"

namespace mpc {
namespace {

TEST(Assembly, FollowsSettingsEditedAfterTheReading) {
  const Assembly read = assemble(loadConfig(test::kCircle));
  Config c = loadConfig(test::kCircle);
  c.plant.payload_kg = 2;
  c.plant.ocp_mass_scale = 1.5;
  const Assembly edited = assemble(c);
  EXPECT_NE(edited.plant_arm, edited.arm);
  EXPECT_DOUBLE_EQ(edited.plant_arm->mj()->body_subtreemass[0],
                   read.plant_arm->mj()->body_subtreemass[0] + 2);
  EXPECT_NEAR(edited.arm->mj()->body_subtreemass[0], 1.5 * read.arm->mj()->body_subtreemass[0],
              1e-12);
  EXPECT_EQ(&edited.dynamics->model(), edited.arm.get());
}

}  // namespace
}  // namespace mpc
