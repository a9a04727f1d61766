// Every arm model in problems/models/: it loads, the analytic provider takes
// it, and its derivatives agree with centered mujoco-fd (armature and damping
// as the file sets them). Then the Panda and the UR5e against what their
// headers say was transcribed from MuJoCo Menagerie: torque limits, armature,
// damping, and the "ee" site at the flange of the last link.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "problems/analytic.h"
#include "problems/mujoco_fd.h"
#include "support.h"

namespace mpc {
namespace {

using Eigen::Vector3d;

const std::string kModelDir = std::string(MPC_SOURCE_DIR) + "/problems/models";

// The files themselves, so that a model added there is tested without being
// named here.
std::vector<std::string> modelNames() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(kModelDir))
    if (entry.path().extension() == ".xml") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::shared_ptr<const ArmModel> loadModel(const std::string& name) {
  return ArmModel::load(kModelDir + "/" + name + ".xml");
}

TEST(ArmModels, TheDirectoryHoldsTheFourArms) {
  EXPECT_EQ(modelNames(),
            (std::vector<std::string>{"iiwa14", "iiwa14_authors", "panda", "ur5e"}));
}

class EveryModel : public ::testing::TestWithParam<std::string> {};

// ArmModel::load throws on a MuJoCo warning and on anything that is not a
// torque-controlled arm; the provider's constructor on what it does not model.
TEST_P(EveryModel, LoadsWithoutWarningAndTheAnalyticProviderAcceptsIt) {
  std::shared_ptr<const ArmModel> arm;
  ASSERT_NO_THROW(arm = loadModel(GetParam()));
  EXPECT_NO_THROW(AnalyticDynamics{arm});
}

// As the authors' model test compares them: central differences of MuJoCo's
// forward dynamics, the same tolerances. Besides the whole fx, its velocity
// rows (dt da/dq and I + dt da/dv) are compared less their identity part,
// which would hide errors in da/dx. Not so its position rows, q + dt v':
// their differences round at |q| eps / h, up to 5e-6 of dt^2 da/dv on the
// UR5e (|q| up to 2 pi), and they are dt times the velocity rows in both
// providers anyway.
TEST_P(EveryModel, AnalyticDerivativesAgreeWithCenteredMujocoFd) {
  const auto arm = loadModel(GetParam());
  const int n = arm->nv();
  auto analytic = makeDynamicsProvider("analytic", arm);
  MujocoFdDynamics fd(arm, true);
  auto a = test::eeData(*analytic, true);
  auto b = test::eeData(fd, true);
  const double dt = 0.01;
  const Mat offsets[2] = {Mat::Zero(n, n), Mat::Identity(n, n)};
  std::mt19937 rng(16);
  for (int trial = 0; trial < 10; ++trial) {
    const Vec x = test::randomState(rng, *arm);
    const Vec u = test::randomTorque(rng, *arm);
    analytic->calcDiff(*a, x, u, dt);
    fd.calcDiff(*b, x, u, dt);
    EXPECT_LT(test::relativeError(b->x_next, a->x_next), 1e-12) << "trial " << trial;
    EXPECT_LT(test::relativeError(b->fx, a->fx), 1e-6) << "trial " << trial;
    for (int c = 0; c < 2; ++c)
      EXPECT_LT(test::relativeError(b->fx.block(n, c * n, n, n) - offsets[c],
                                    a->fx.block(n, c * n, n, n) - offsets[c]),
                1e-6)
          << "trial " << trial << ", fx velocity rows, block " << c;
    EXPECT_LT(test::relativeError(b->fu, a->fu), 1e-6) << "trial " << trial;
    EXPECT_LT(test::relativeError(b->frame(0).jac, a->frame(0).jac), 1e-9) << "trial " << trial;
    EXPECT_LT(test::relativeError(b->frame(0).rot, a->frame(0).rot), 1e-12) << "trial " << trial;
    EXPECT_LT(test::relativeError(b->frame(0).ang_jac, a->frame(0).ang_jac), 1e-9)
        << "trial " << trial;
    EXPECT_LT(test::relativeError(b->gravity, a->gravity), 1e-9) << "trial " << trial;
    EXPECT_LT(test::relativeError(b->gravity_dq, a->gravity_dq), 1e-6) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(ArmModels, EveryModel, ::testing::ValuesIn(modelNames()),
                         [](const auto& info) { return info.param; });

// A model's per-dof numbers as its header states them.
struct Stated {
  std::string model;
  std::vector<double> torque_limit_nm;
  double armature, damping;
  std::string last_link;
  Vector3d ee_offset;  // in the last link's frame
};

const Stated kStated[] = {
    {"panda", {87, 87, 87, 87, 12, 12, 12}, 0.1, 1.0, "link7", {0, 0, 0.107}},
    // Menagerie's UR5e sets armature only; its attachment site is the flange.
    {"ur5e", {150, 150, 150, 28, 28, 28}, 0.1, 0.0, "wrist_3_link", {0, 0.1, 0}},
};

TEST(ArmModels, TorqueLimitsArmatureAndDampingAreAsStated) {
  for (const Stated& s : kStated) {
    const auto arm = loadModel(s.model);
    const mjModel* m = arm->mj();
    ASSERT_EQ(arm->nv(), static_cast<int>(s.torque_limit_nm.size())) << s.model;
    for (int k = 0; k < arm->nv(); ++k) {
      EXPECT_EQ(arm->torqueLower()[k], -s.torque_limit_nm[k]) << s.model << " dof " << k;
      EXPECT_EQ(arm->torqueUpper()[k], s.torque_limit_nm[k]) << s.model << " dof " << k;
      EXPECT_EQ(m->dof_armature[k], s.armature) << s.model << " dof " << k;
      EXPECT_EQ(m->dof_damping[k], s.damping) << s.model << " dof " << k;
      EXPECT_EQ(m->dof_frictionloss[k], 0) << s.model << " dof " << k;
    }
  }
}

TEST(ArmModels, EeSiteSitsOnTheLastLinkAtTheFlange) {
  for (const Stated& s : kStated) {
    const auto arm = loadModel(s.model);
    const mjModel* m = arm->mj();
    const int link = mj_name2id(m, mjOBJ_BODY, s.last_link.c_str());
    ASSERT_GE(link, 0) << s.model;
    // The last link: the body the last joint moves, with nothing below it.
    EXPECT_EQ(m->jnt_bodyid[m->njnt - 1], link) << s.model;
    EXPECT_EQ(link, m->nbody - 1) << s.model;
    EXPECT_EQ(m->site_bodyid[arm->eeSite()], link) << s.model;
    EXPECT_EQ(Eigen::Map<const Vector3d>(m->site_pos + 3 * arm->eeSite()), s.ee_offset)
        << s.model;
  }
}

// At q = 0 the flange is where the vendors' DH parameters put it: Franka's
// (d1 0.333, d3 0.316, a4 0.0825, a5 -0.0825, d5 0.384, a7 0.088, flange
// 0.107) exactly; UR's for the UR5e (d1 0.1625, a2 -0.425, a3 -0.3922,
// d4 0.1333, d5 0.0997, d6 0.0996) to Menagerie's millimetre rounding.
TEST(ArmModels, FlangeAtZeroIsTheVendorsDhPosition) {
  const struct {
    std::string model;
    Vector3d flange;
    double tolerance_m;
  } cases[] = {
      {"panda", {0.088, 0, 0.333 + 0.316 + 0.384 - 0.107}, 1e-12},
      {"ur5e", {-0.425 - 0.3922, -0.1333 - 0.0996, 0.1625 - 0.0997}, 1.5e-3},
  };
  for (const auto& c : cases) {
    const auto arm = loadModel(c.model);
    MjDataPtr data = arm->makeData();
    mj_kinematics(arm->mj(), data.get());
    const Vector3d ee = Eigen::Map<const Vector3d>(data->site_xpos + 3 * arm->eeSite());
    EXPECT_LE((ee - c.flange).cwiseAbs().maxCoeff(), c.tolerance_m)
        << c.model << ": " << ee.transpose();
  }
}

}  // namespace
}  // namespace mpc
