#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "support.h"

namespace mpc {
namespace {

TEST(Model, LoadsReferenceMassesRangesAndTorqueLimits) {
  const mjModel* m = test::arm()->mj();
  ASSERT_EQ(m->nv, 7);
  const double masses[] = {5.76, 6.35, 3.5, 3.5, 3.5, 1.8, 1.2};
  const double range_deg[] = {170, 120, 170, 120, 170, 120, 175};
  const double torque[] = {320, 320, 176, 176, 110, 40, 40};
  for (int j = 0; j < 7; ++j) {
    const int body = m->jnt_bodyid[j];
    EXPECT_DOUBLE_EQ(m->body_mass[body], masses[j]) << "link" << j + 1;
    EXPECT_NEAR(m->jnt_range[2 * j + 1], range_deg[j] * M_PI / 180, 1e-5) << "joint" << j + 1;
    EXPECT_NEAR(m->jnt_range[2 * j], -range_deg[j] * M_PI / 180, 1e-5) << "joint" << j + 1;
    EXPECT_EQ(test::arm()->torqueUpper()[j], torque[j]);
    EXPECT_EQ(test::arm()->torqueLower()[j], -torque[j]);
  }
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.001);
  EXPECT_DOUBLE_EQ(m->body_mass[mj_name2id(m, mjOBJ_BODY, "base")], 5.0);
}

TEST(Model, EndEffectorSiteIsTheContactFrameAndToolTipIsBeyondTheFlange) {
  const mjModel* m = test::arm()->mj();
  const int link7 = mj_name2id(m, mjOBJ_BODY, "link7");
  const int ee = test::arm()->eeSite();
  EXPECT_EQ(ee, mj_name2id(m, mjOBJ_SITE, "ee"));
  EXPECT_EQ(m->site_bodyid[ee], link7);
  EXPECT_DOUBLE_EQ(m->site_pos[3 * ee + 2], 0.04);
  const int tool_tip = mj_name2id(m, mjOBJ_SITE, "tool_tip");
  ASSERT_GE(tool_tip, 0);
  EXPECT_EQ(m->site_bodyid[tool_tip], link7);
  EXPECT_DOUBLE_EQ(m->site_pos[3 * tool_tip + 2], 0.09);
}

TEST(Model, EndEffectorSiteIsChosenByName) {
  const auto arm =
      ArmModel::load(std::string(MPC_SOURCE_DIR) + "/problems/models/iiwa14.xml", "tool_tip");
  EXPECT_EQ(arm->eeSite(), mj_name2id(arm->mj(), mjOBJ_SITE, "tool_tip"));
}

TEST(Model, MissingEndEffectorSiteIsAnErrorNamingIt) {
  const std::string path = std::string(MPC_SOURCE_DIR) + "/problems/models/iiwa14_authors.xml";
  try {
    ArmModel::load(path, "tool_tip");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "model file " + path + ": no site named 'tool_tip'");
  }
}

TEST(Model, MissingFileIsAnErrorNamingIt) {
  try {
    ArmModel::load("/nonexistent/arm.xml");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/arm.xml"), std::string::npos) << e.what();
  }
}

TEST(Model, MalformedFileIsAnErrorNamingIt) {
  const std::string path = testing::TempDir() + "/malformed.xml";
  std::ofstream(path) << "<mujoco><worldbody><body></mujoco>";
  try {
    ArmModel::load(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not load"), std::string::npos) << e.what();
  }
}

// The message ArmModel::load gives for a model file with this text.
std::string rejectionOf(const std::string& name, const std::string& xml) {
  const std::string path = testing::TempDir() + "/" + name + ".xml";
  std::ofstream(path) << xml;
  try {
    ArmModel::load(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Model, NoJointsABadTimestepAndLoadWarningsAreRejectedNamingTheFile) {
  const std::string arm = R"(<worldbody><body><joint name="j" type="hinge"/><geom size="0.1"/>
    <site name="ee"/></body></worldbody><actuator><motor joint="j" ctrllimited="true" ctrlrange="-1 1"/></actuator>)";
  EXPECT_EQ(rejectionOf("nojoints", "<mujoco><worldbody><site name=\"ee\"/></worldbody></mujoco>"),
            "model file " + testing::TempDir() + "/nojoints.xml: has no joints");
  for (const char* timestep : {"0", "-0.001", "inf"}) {
    const std::string message = rejectionOf("timestep", std::string("<mujoco><option timestep=\"") +
                                                            timestep + "\"/>" + arm + "</mujoco>");
    EXPECT_NE(message.find("option timestep must be a positive number"), std::string::npos)
        << message;
  }
  const std::string message =
      rejectionOf("nan", "<mujoco><option timestep=\"nan\"/>" + arm + "</mujoco>");
  EXPECT_NE(message.find("MuJoCo warns while loading it: XML contains a 'NaN'"), std::string::npos)
      << message;
  // A compile-time warning: MuJoCo's test step finds the dynamics unstable.
  std::ifstream in(std::string(MPC_SOURCE_DIR) + "/problems/models/iiwa14.xml");
  std::string iiwa((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string gravity = "gravity=\"0 0 -9.81\"";
  ASSERT_NE(iiwa.find(gravity), std::string::npos);
  const std::string unstable = rejectionOf(
      "gravity", iiwa.replace(iiwa.find(gravity), gravity.size(), "gravity=\"0 0 -1e300\""));
  EXPECT_NE(unstable.find("MuJoCo warns while loading it: Nan, Inf or huge value in QACC"),
            std::string::npos)
      << unstable;
}

TEST(Model, ArmWithoutMotorsIsRejected) {
  const std::string path = testing::TempDir() + "/nomotor.xml";
  std::ofstream(path) << R"(<mujoco><worldbody><body><joint type="hinge"/>
    <geom size="0.1"/><site name="ee"/></body></worldbody></mujoco>)";
  EXPECT_THROW(ArmModel::load(path), std::runtime_error);
}

}  // namespace
}  // namespace mpc
