#include <gtest/gtest.h>

#include "harness/app/config.h"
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
  EXPECT_EQ(loadError(c, {"constraints.ee_half_spaces=[{\"normal\":[0,0,1],\"offset_m\":1,"
                          "\"site\":\"foo\"}]"}),
            c + ": --set constraints.ee_half_spaces[0].site: no site named 'foo' in model " +
                MPC_SOURCE_DIR + "/problems/models/iiwa14_authors.xml (sites: ee)");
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

// The list and the object spelling read the same families and bounds (the
// scenario configs are in the list's; the metrics echo the object's).
TEST(ConstraintConfig, TheListAndTheObjectSpellingAgree) {
  const std::string& c = test::kCircle;
  const Config list = loadConfig(
      c, {"constraints=[{\"type\": \"torque\", \"limits_nm\": [9, 9, 9, 9, 9, 9, 9]}, "
          "{\"type\": \"ee_half_spaces\", \"planes\": [{\"normal\": [0, 0, -1], "
          "\"offset_m\": -0.2}]}, {\"type\": \"joint_position\", \"margin_rad\": 0.1}]"});
  const Config object = loadConfig(
      c, {"constraints.torque.enabled=true", "constraints.torque.limits_nm=[9, 9, 9, 9, 9, 9, 9]",
          "constraints.ee_half_spaces=[{\"normal\": [0, 0, -1], \"offset_m\": -0.2}]",
          "constraints.joint_position.enabled=true", "constraints.joint_position.margin_rad=0.1"});
  EXPECT_EQ(toJson(list)["constraints"], toJson(object)["constraints"]);
  // Rows in the registry's order, whatever the list's.
  ASSERT_EQ(list.ocp.constraints.size(), 2u);
  EXPECT_EQ(list.ocp.constraints[0].name, "joint_position");
  EXPECT_TRUE(list.ocp.control_bounds.enabled());
}

TEST(ConstraintConfig, ListErrorsNameTheEntry) {
  const std::string& c = test::kCircle;
  const auto set = [&](const std::string& list) { return loadError(c, {"constraints=" + list}); };
  const std::string types = constraintTypes().joinedNames() + ", torque";
  EXPECT_EQ(set("[{\"margin_rad\": 1}]"),
            c + ": --set constraints[0].type: is required (one of " + types + ")");
  EXPECT_EQ(set("[{\"type\": \"wall\"}]"),
            c + ": --set constraints[0].type: unknown constraint type 'wall' (valid: " + types +
                ")");
  EXPECT_EQ(set("[{\"type\": \"torque\"}, {\"type\": \"torque\"}]"),
            c + ": --set constraints[1].type: 'torque' is given twice (one entry per type)");
  EXPECT_EQ(set("[{\"type\": \"ee_half_spaces\", \"planes\": [{\"normal\": [0, 2, 0], "
                "\"offset_m\": 0}]}]"),
            c + ": --set constraints[0].planes[0].normal: must be a unit vector (its norm is 2)");
  EXPECT_EQ(set("[{\"type\": \"ee_half_spaces\"}]"),
            c + ": --set constraints[0].planes: is required (an array of {normal, offset_m})");
  EXPECT_EQ(set("[{\"type\": \"joint_velocity\", \"enabled\": true}]"),
            c + ": --set constraints[0].enabled: unknown key");
  EXPECT_EQ(set("3"),
            c + ": --set constraints: must be a list of entries, each {\"type\": ...} (got 3)");
  // An entry of a list-spelled config, by index.
  EXPECT_EQ(loadError(test::kWall, {"constraints[0].planes[0].offset_m=200"}),
            test::kWall +
                ": --set constraints[0].planes[0].offset_m: must be in [-100, 100] (got 200)");
}

}  // namespace
}  // namespace mpc
