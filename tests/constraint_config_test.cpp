#include <gtest/gtest.h>

#include "harness/config.h"
#include "harness_support.h"
#include "problems/constraints/state_bounds.h"
#include "tests/constraint_support.h"

namespace mpc {
namespace {

std::string loadError(const std::string& path, const std::vector<std::string>& overrides) {
  try {
    loadConfig(path, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ConstraintConfig, FamiliesAreOffUnlessEnabled) {
  const Config c = loadConfig(test::kCircle);
  EXPECT_TRUE(ConstraintSet(c.ocp.constraints, 7).empty());
  const Config v = loadConfig(test::kCircle, {"constraints.joint_velocity.enabled=true"});
  ASSERT_EQ(v.ocp.constraints.size(), 1u);
  const Vec limits = kukaIiwa14VelocityLimits();
  EXPECT_EQ(v.ocp.constraints[0].residual->keys()["limit_rad_s"],
            nlohmann::json(std::vector<double>(limits.data(), limits.data() + 7)));
  EXPECT_NEAR(kukaIiwa14VelocityLimits()[3], 75 * M_PI / 180, 1e-15);
}

TEST(ConstraintConfig, MarginShrinksTheModelsRanges) {
  const Config c = loadConfig(test::kCircle, {"constraints.joint_position.enabled=true",
                                              "constraints.joint_position.margin_rad=0.1"});
  ASSERT_EQ(c.ocp.constraints.size(), 1u);
  const nlohmann::json keys = c.ocp.constraints[0].residual->keys();
  EXPECT_NEAR(keys["upper_rad"][1].get<double>(), 2.0944 - 0.1, 1e-12);
  EXPECT_NEAR(keys["lower_rad"][6].get<double>(), -3.05433 + 0.1, 1e-12);
}

TEST(ConstraintConfig, ScenariosParseBackToThemselves) {
  for (const std::string& path : {test::kWall, test::kJointLimit}) {
    const nlohmann::json resolved = toJson(loadConfig(path));
    EXPECT_EQ(toJson(parseConfig(resolved, "/elsewhere")), resolved) << path;
    EXPECT_FALSE(ConstraintSet(loadConfig(path).ocp.constraints, 7).empty()) << path;
  }
}

TEST(ConstraintConfig, ErrorsNameTheKey) {
  const std::string& c = test::kCircle;
  EXPECT_EQ(
      loadError(c, {"constraints.ee_half_spaces=[{\"normal\":[0,0,2],\"offset_m\":1}]"}),
      c + ": --set constraints.ee_half_spaces[0].normal: must be a unit vector (its norm is 2)");
  EXPECT_EQ(loadError(c, {"constraints.ee_half_spaces=[{\"normal\":[0,0,1]}]"}),
            c + ": --set constraints.ee_half_spaces[0].offset_m: is required (metres)");
  EXPECT_EQ(loadError(c, {"constraints.joint_positon.enabled=true"}),
            c + ": constraints.joint_positon: unknown key");
  EXPECT_NE(loadError(c, {"constraints.joint_position.enabled=true",
                          "constraints.joint_position.margin_rad=2.5"})
                .find("constraints.joint_position.margin_rad: joint 1's range"),
            std::string::npos);
  EXPECT_EQ(
      loadError(c, {"constraints.joint_velocity.limit_rad_s=[1,1,1,1,1,1,0]",
                    "constraints.joint_velocity.enabled=true"}),
      c + ": --set constraints.joint_velocity.limit_rad_s[6]: must be finite and > 0 (got 0)");
  // KUKA's limits are the iiwa's: another arm must give its own.
  const std::string panda = loadError(
      c, {"model=../problems/models/panda.xml", "constraints.joint_velocity.enabled=true"});
  EXPECT_NE(panda.find("constraints.joint_velocity.limit_rad_s: has no default"), std::string::npos)
      << panda;
}

}  // namespace
}  // namespace mpc
