// The dynamics providers' factory and the mujoco-fd provider (the analytic
// provider has analytic_test.cpp).
#include <gtest/gtest.h>

#include <random>

#include "problems/mujoco_fd.h"
#include "support.h"

namespace mpc {
namespace {

TEST(MujocoFd, CenteredDerivativesAgreeWithAnalytic) {
  auto analytic = makeDynamicsProvider("analytic", test::arm());
  MujocoFdDynamics fd(test::arm(), true);
  auto a = analytic->createData();
  auto b = fd.createData();
  std::mt19937 rng(6);
  for (int trial = 0; trial < 10; ++trial) {
    const Vec x = test::randomState(rng, *test::arm());
    const Vec u = test::randomTorque(rng, *test::arm());
    analytic->calcDiff(*a, x, u, 0.01);
    fd.calcDiff(*b, x, u, 0.01);
    EXPECT_LT(test::relativeError(b->x_next, a->x_next), 1e-12);
    EXPECT_LT(test::relativeError(b->fx, a->fx), 1e-6);
    EXPECT_LT(test::relativeError(b->fu, a->fu), 1e-6);
    EXPECT_LT(test::relativeError(b->ee_jac, a->ee_jac), 1e-9);
    EXPECT_LT(test::relativeError(b->gravity, a->gravity), 1e-9);
    EXPECT_LT(test::relativeError(b->gravity_dq, a->gravity_dq), 1e-6);
  }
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
