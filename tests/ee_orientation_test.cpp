// The end-effector orientation term: the SO(3) log and its right Jacobian
// inverse, the residual's Jacobian and products on both providers and two
// arms against finite differences, its behaviour at |r| = pi, and a closed
// loop with it on.
#include "problems/costs/ee_orientation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "harness/loop/closed_loop.h"
#include "harness_support.h"
#include "support.h"

namespace mpc {
namespace {

using Eigen::AngleAxisd;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

const double kPi = 3.14159265358979323846;

Matrix3d expSo3(const Vector3d& r) {
  const double t = r.norm();
  return t == 0 ? Matrix3d::Identity() : AngleAxisd(t, r / t).toRotationMatrix();
}

Vector3d randomAxis(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

const double kAngles[] = {0,   1e-12, 1e-6, 1e-2 * (1 - 1e-9), 1e-2 * (1 + 1e-9),
                          0.3, 1,     2.5,  kPi - 1e-3,        kPi - 1e-6};

TEST(RotationLog, InvertsTheExponentialForAnglesUpToPi) {
  std::mt19937 rng(21);
  for (double angle : kAngles)
    for (int trial = 0; trial < 20; ++trial) {
      const Vector3d r = angle * randomAxis(rng);
      EXPECT_LT((rotationLog(expSo3(r)) - r).norm(), 1e-12) << "angle " << angle;
    }
}

// Past pi the shorter rotation is the other way round: r flips sign and its
// angle stays within pi, so the cost w/2 |r|^2 is continuous across pi.
TEST(RotationLog, FlipsSignAcrossPiWithAContinuousAngle) {
  std::mt19937 rng(22);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector3d axis = randomAxis(rng);
    for (double eps : {1e-3, 1e-7}) {
      const Vector3d below = rotationLog(expSo3((kPi - eps) * axis));
      const Vector3d above = rotationLog(expSo3((kPi + eps) * axis));
      EXPECT_LT((below - (kPi - eps) * axis).norm(), 1e-9) << "eps " << eps;
      EXPECT_LT((above + (kPi - eps) * axis).norm(), 1e-9) << "eps " << eps;
      EXPECT_NEAR(below.squaredNorm(), above.squaredNorm(), 1e-8) << "eps " << eps;
    }
    // At pi itself r is +-pi axis, either sign.
    const Vector3d at = rotationLog(expSo3(kPi * axis));
    EXPECT_NEAR(at.norm(), kPi, 1e-9);
    EXPECT_LT(at.cross(axis).norm(), 1e-7);
  }
}

// J_r^{-1}(r) is d log(exp(r) exp(d)) / dd at d = 0.
TEST(RightJacobianInverse, IsTheLogsDerivativeUnderARightPerturbation) {
  std::mt19937 rng(23);
  const double h = 1e-6;
  for (double angle : kAngles)
    for (int trial = 0; trial < 5; ++trial) {
      const Vector3d r = angle * randomAxis(rng);
      const Matrix3d rotation = expSo3(r);
      Matrix3d fd;
      for (int i = 0; i < 3; ++i) {
        const Vector3d d = h * Vector3d::Unit(i);
        fd.col(i) =
            (rotationLog(rotation * expSo3(d)) - rotationLog(rotation * expSo3(-d))) / (2 * h);
      }
      EXPECT_LT((rightJacobianInverse(r) - fd).norm(), 1e-7) << "angle " << angle;
    }
  // Finite at pi (singular only at 2 pi), and its series meets the closed form.
  EXPECT_TRUE(rightJacobianInverse(kPi * Vector3d::UnitX()).allFinite());
  const Vector3d axis = randomAxis(rng);
  EXPECT_LT((rightJacobianInverse(std::nextafter(1e-2, 0.0) * axis) -
             rightJacobianInverse(1e-2 * axis))
                .norm(),
            1e-15);
}

// The residual on a model and provider at random states, its reference a
// rotation of at most 2.5 rad from the site's orientation there.
class OrientationResidual : public ::testing::TestWithParam<std::tuple<const char*, const char*>> {
 protected:
  void SetUp() override {
    arm = ArmModel::load(std::string(MPC_SOURCE_DIR) + "/problems/models/" +
                         std::get<1>(GetParam()) + ".xml");
    provider = makeDynamicsProvider(std::get<0>(GetParam()), arm);
  }
  std::shared_ptr<const ArmModel> arm;
  std::unique_ptr<DynamicsProvider> provider;
};

TEST_P(OrientationResidual, JacobianAndProductsMatchFiniteDifferences) {
  const int nv = arm->nv();
  auto dyn = test::eeData(*provider, true), moved = test::eeData(*provider, true);
  const Vec x_ref = Vec::Zero(2 * nv), none;
  const EeOrientation residual({*provider, x_ref, 0.04, none, none}, {arm->eeSite(), ""},
                               std::nullopt);
  test::ResidualOnNode on(residual, *dyn), moved_on(residual, *moved);
  ResidualData *data = on.data.get(), *moved_data = moved_on.data.get();
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> angle(0.1, 2.5), unit(-1, 1);
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Vec x = test::randomState(rng, *arm), u = Vec::Zero(nv);
    provider->kinematics(*dyn, x.head(nv), true);
    const Quaterniond reference(dyn->frame(0).rot * expSo3(angle(rng) * randomAxis(rng)));
    static_cast<EeOrientation::Params&>(*on.params).setReference(reference);
    static_cast<EeOrientation::Params&>(*moved_on.params).setReference(reference);
    const VecRef xr = x, ur = u;
    const NodePoint p{xr, ur, *dyn};
    residual.calc(*data, p);
    Mat rx(3, 2 * nv), ru(3, nv);
    residual.jacobians(*data, p, rx, ru);

    Mat fd(3, nv);
    for (int i = 0; i < nv; ++i) {
      Vec r[2];
      for (int side = 0; side < 2; ++side) {
        Vec xs = x;
        xs[i] += side ? -h : h;
        provider->kinematics(*moved, xs.head(nv), false);
        const VecRef xsr = xs;
        residual.calc(*moved_data, {xsr, ur, *moved});
        r[side] = moved_data->r;
      }
      fd.col(i) = (r[0] - r[1]) / (2 * h);
    }
    EXPECT_LT(test::relativeError(rx.leftCols(nv), fd), 1e-6) << "trial " << trial;
    EXPECT_EQ(rx.rightCols(nv).norm(), 0);
    EXPECT_EQ(ru.norm(), 0);

    // The products are the dense Jacobian's.
    const Vec g = Vec::NullaryExpr(3, [&] { return unit(rng); });
    const double c = 0.7;
    CostDerivatives out(2 * nv, nv);
    residual.addVjp(*data, p, c, g, out);
    residual.addGaussNewton(*data, p, c, out);
    EXPECT_LT(test::relativeError(out.lx, c * rx.transpose() * g), 1e-12) << "trial " << trial;
    EXPECT_LT(test::relativeError(out.lxx, c * rx.transpose() * rx), 1e-12) << "trial " << trial;
    EXPECT_EQ(out.lu.norm() + out.lg.norm() + out.luu.norm() + out.lux.norm(), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(EeOrientation, OrientationResidual,
                         ::testing::Combine(::testing::Values("analytic", "mujoco-fd"),
                                            ::testing::Values("iiwa14", "panda")),
                         [](const auto& info) {
                           std::string name =
                               std::string(std::get<0>(info.param)) + "_" + std::get<1>(info.param);
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

// 300 cycles through the circle's start, the term on at the default reference
// (the site's orientation at q0), with agd and ddp.
TEST(EeOrientationClosedLoop, AgdAndDdpStayFiniteWithTheTermOn) {
  const std::vector<std::vector<std::string>> solvers = {
      {}, {"solver.name=ddp", "solver.budget.iterations=2"}};
  for (const auto& solver : solvers) {
    std::vector<std::string> overrides = {"ocp.weights.ee_orientation=1", "task.start_s=0.1",
                                          "task.score_from_s=0"};
    overrides.insert(overrides.end(), solver.begin(), solver.end());
    const RunResult run = test::runAssembled(test::shortCircle(0.3, overrides));
    ASSERT_EQ(run.metrics["status"], "ok");
    EXPECT_EQ(run.metrics["cycles"], 300);
    const nlohmann::json& cost = run.metrics["running_cost"];
    ASSERT_TRUE(cost["ee_orientation"].is_number());
    EXPECT_GT(cost["ee_orientation"].get<double>(), 0);
    EXPECT_TRUE(run.metrics["tracking_error_mm"]["rms"].is_number());
    for (const CycleRecord& c : run.cycles) ASSERT_TRUE(std::isfinite(c.cost.total()));
  }
  // Off (the default), the metrics keep their columns.
  const RunResult off = test::runAssembled(test::shortCircle(0.05, {"task.score_from_s=0"}));
  EXPECT_FALSE(off.metrics["running_cost"].contains("ee_orientation"));
}

}  // namespace
}  // namespace mpc
