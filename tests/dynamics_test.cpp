// The dynamics providers' factory and the mujoco-fd provider (the analytic
// provider has analytic_test.cpp).
#include <gtest/gtest.h>

#include <random>

#include "problems/costs/ee_orientation.h"
#include "problems/mujoco_fd.h"
#include "support.h"

namespace mpc {
namespace {

TEST(MujocoFd, CenteredDerivativesAgreeWithAnalytic) {
  auto analytic = makeDynamicsProvider("analytic", test::arm());
  MujocoFdDynamics fd(test::arm(), true);
  auto a = test::eeData(*analytic);
  auto b = test::eeData(fd);
  std::mt19937 rng(6);
  for (int trial = 0; trial < 10; ++trial) {
    const Vec x = test::randomState(rng, *test::arm());
    const Vec u = test::randomTorque(rng, *test::arm());
    analytic->calcDiff(*a, x, u, 0.01);
    fd.calcDiff(*b, x, u, 0.01);
    EXPECT_LT(test::relativeError(b->x_next, a->x_next), 1e-12);
    EXPECT_LT(test::relativeError(b->fx, a->fx), 1e-6);
    EXPECT_LT(test::relativeError(b->fu, a->fu), 1e-6);
    EXPECT_LT(test::relativeError(b->frame(0).jac, a->frame(0).jac), 1e-9);
    EXPECT_LT(test::relativeError(b->gravity, a->gravity), 1e-9);
    EXPECT_LT(test::relativeError(b->gravity_dq, a->gravity_dq), 1e-6);
  }
}

// Two frames, the ee site's without its rotation and the elbow's with it:
// the analytic provider's Jacobians against central differences of its
// positions and rotations, and its values against centered mujoco-fd's.
TEST(Frames, TwoSitesMatchFiniteDifferencesAndMujocoFd) {
  const auto arm = test::arm();
  auto analytic = makeDynamicsProvider("analytic", arm);
  MujocoFdDynamics fd(arm, true);
  const int elbow = mj_name2id(arm->mj(), mjOBJ_SITE, "elbow");
  ASSERT_GE(elbow, 0);
  auto a = analytic->createData(), b = fd.createData(), moved = analytic->createData();
  for (DynamicsData* d : {a.get(), b.get(), moved.get()}) {
    ASSERT_EQ(d->addFrame(arm->eeSite(), false), 0);
    ASSERT_EQ(d->addFrame(elbow, true), 1);
  }
  const int n = arm->nv();
  const double h = 1e-6;
  std::mt19937 rng(9);
  for (int trial = 0; trial < 5; ++trial) {
    const Vec x = test::randomState(rng, *arm), u = test::randomTorque(rng, *arm);
    analytic->calcDiff(*a, x, u, 0.01);
    fd.calcDiff(*b, x, u, 0.01);
    for (int f = 0; f < 2; ++f) {
      Matrix3X jac(3, n), ang_jac(3, n);
      for (int i = 0; i < n; ++i) {
        Vec q = x.head(n);
        q[i] += h;
        analytic->kinematics(*moved, q, false);
        const Eigen::Vector3d pos = moved->frame(f).pos;
        const Eigen::Matrix3d rot = moved->frame(f).rot;
        q[i] -= 2 * h;
        analytic->kinematics(*moved, q, false);
        jac.col(i) = (pos - moved->frame(f).pos) / (2 * h);
        // R(q + h) R(q - h)^T = exp(2 h [w]x), w the world-frame angular velocity.
        ang_jac.col(i) = rotationLog(rot * moved->frame(f).rot.transpose()) / (2 * h);
      }
      const Frame &fa = a->frame(f), &fb = b->frame(f);
      const std::string what = "trial " + std::to_string(trial) + ", frame " + std::to_string(f);
      EXPECT_LT(test::relativeError(fa.jac, jac), 1e-7) << what;
      EXPECT_LT((fa.pos - fb.pos).norm(), 1e-12) << what;
      EXPECT_LT(test::relativeError(fb.jac, fa.jac), 1e-9) << what;
      if (f == 0) {
        // Not asked for: not computed.
        EXPECT_EQ(fa.rot, Eigen::Matrix3d::Identity()) << what;
        EXPECT_EQ(fa.ang_jac.norm(), 0) << what;
        continue;
      }
      EXPECT_LT(test::relativeError(fa.ang_jac, ang_jac), 1e-7) << what;
      EXPECT_LT(test::relativeError(fb.rot, fa.rot), 1e-12) << what;
      EXPECT_LT(test::relativeError(fb.ang_jac, fa.ang_jac), 1e-9) << what;
    }
  }
}

TEST(Frames, ASiteAskedForTwiceIsOneFrameWithTheRotationsMerged) {
  auto d = makeDynamicsProvider("analytic", test::arm())->createData();
  const int ee = test::arm()->eeSite();
  EXPECT_EQ(d->addFrame(ee, false), 0);
  EXPECT_EQ(d->addFrame(ee, true), 0);
  EXPECT_EQ(d->addFrame(ee, false), 0);
  EXPECT_EQ(d->frameCount(), 1);
  EXPECT_TRUE(d->frame(0).rotation);
}

TEST(Dynamics, UnknownProviderListsTheValidOnes) {
  try {
    makeDynamicsProvider("pinocchio", test::arm());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("analytic, mujoco-fd"), std::string::npos);
  }
}

}  // namespace
}  // namespace mpc
