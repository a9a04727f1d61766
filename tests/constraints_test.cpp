#include <gtest/gtest.h>

#include <random>

#include "problems/constraints/constraint_set.h"
#include "problems/constraints/ee_half_spaces.h"
#include "problems/constraints/state_bounds.h"
#include "problems/ocp.h"
#include "tests/constraint_support.h"
#include "tests/support.h"

namespace mpc {
namespace {

// Every family at once: joint ranges at 80 % of the model's, KUKA's speeds,
// a table, a wall and a slanted plane.
struct Settings {
  Vec joint_lower_rad, joint_upper_rad, joint_velocity_rad_s;
  std::vector<HalfSpace> ee_half_spaces;
  // Throws std::invalid_argument on bad settings, as the families check them.
  std::vector<ConstraintFamily> families() const {
    return {{"joint_position", StateBounds::jointPositions(joint_lower_rad, joint_upper_rad)},
            {"joint_velocity", StateBounds::jointVelocities(joint_velocity_rad_s)},
            {"ee_half_spaces", std::make_shared<EeHalfSpaces>(ee_half_spaces)}};
  }
};

Settings allFamilies(const ArmModel& arm) {
  Settings s;
  s.joint_upper_rad =
      0.8 * Eigen::Map<const Eigen::Matrix<double, 2, 7>>(arm.mj()->jnt_range).row(1).transpose();
  s.joint_lower_rad = -s.joint_upper_rad;
  s.joint_velocity_rad_s = kukaIiwa14VelocityLimits();
  const keys::Site ee{arm.eeSite(), ""};
  s.ee_half_spaces = {{Eigen::Vector3d(0, 0, -1), -0.2, ee},
                      {Eigen::Vector3d(0, 1, 0), 0.1, ee},
                      {Eigen::Vector3d(0.6, 0.8, 0), 0.5, ee}};
  return s;
}

Vec valuesAt(const ConstraintSet& set, ConstraintSet::Data& data, const DynamicsProvider& p,
             DynamicsData& d, const Vec& x) {
  p.kinematics(d, x.head(p.nv()), false);
  Vec g(set.dim());
  set.calc(data, d, x, g);
  return g;
}

TEST(Constraints, FamiliesStackTheirRowsInOrder) {
  const ConstraintSet set(allFamilies(*test::arm()).families(), 7);
  ASSERT_EQ(set.families().size(), 3u);
  EXPECT_EQ(set.families()[0].name, "joint_position");
  EXPECT_EQ(set.families()[1].name, "joint_velocity");
  EXPECT_EQ(set.families()[2].name, "ee_half_spaces");
  EXPECT_EQ(set.families()[1].row, 14);
  EXPECT_EQ(set.families()[2].row, 28);
  EXPECT_EQ(set.dim(), 31);
  EXPECT_TRUE(ConstraintSet({}, 7).empty());
  EXPECT_TRUE(test::holdsInOrder(constraintTypes().names(),
                                 {"joint_position", "joint_velocity", "ee_half_spaces"}));
}

// The values mean what configs/README.md says: at the paper's q0 the contact
// point is at z = 0.2228 m, 2.28 cm above a table at z = 0.2; a joint at its
// upper bound or a speed at its limit reads 0, inside reads < 0.
TEST(Constraints, ValuesAreSignedDistancesToTheBounds) {
  auto provider = makeDynamicsProvider("analytic", test::arm());
  const Settings s = allFamilies(*test::arm());
  const ConstraintSet set(s.families(), 7);
  auto d = provider->createData();
  const auto data = set.createData(set.addFrames(*d));
  Vec x = Vec::Zero(14);
  x.head(7) = paperInitialConfiguration();
  x[0] = s.joint_upper_rad[0];         // joint 0 at its upper bound
  x[7 + 3] = -75 * M_PI / 180 - 0.01;  // joint 3 0.01 rad/s beyond its speed limit
  const Vec g = valuesAt(set, *data, *provider, *d, x);
  EXPECT_NEAR(g[0], 0, 1e-12);
  // Its lower bound is the whole range away.
  EXPECT_NEAR(g[7], s.joint_lower_rad[0] - s.joint_upper_rad[0], 1e-12);
  EXPECT_NEAR(g[14 + 7 + 3], 0.01, 1e-12);
  EXPECT_LT(g.segment(14, 7).maxCoeff(), 0);
  x[0] = 0;
  const Vec at_q0 = valuesAt(set, *data, *provider, *d, x);
  EXPECT_NEAR(at_q0[28], 0.2 - 0.2228, 1e-4);
  EXPECT_NEAR(violation(g, 14, 14), 0.01, 1e-12);
  EXPECT_EQ(violation(at_q0, 0, 14), 0.0);
}

// The set's Jacobian against central differences of its values, and its
// transposed product (the adjoint pass's) against the Jacobian.
void expectJacobiansMatchCentralDifferences(const ConstraintSet& set) {
  auto provider = makeDynamicsProvider("analytic", test::arm());
  auto d = provider->createData();
  const auto data = set.createData(set.addFrames(*d));
  std::mt19937 rng(3);
  const double h = 1e-6;
  for (int trial = 0; trial < 5; ++trial) {
    const Vec x = test::randomState(rng, *test::arm());
    Mat fd(set.dim(), 14);
    for (int j = 0; j < 14; ++j) {
      Vec plus = x, minus = x;
      plus[j] += h;
      minus[j] -= h;
      fd.col(j) =
          (valuesAt(set, *data, *provider, *d, plus) - valuesAt(set, *data, *provider, *d, minus)) /
          (2 * h);
    }
    provider->kinematics(*d, x.head(7), true);
    Mat gx(set.dim(), 14);
    set.jacobian(*data, *d, x, gx);
    EXPECT_LT(test::relativeError(gx, fd), 1e-7) << "trial " << trial;
    const Vec w = Vec::Random(set.dim());
    Vec lx = Vec::Ones(14);
    set.addJacobianTransposeTimes(*data, *d, x, w, lx);
    EXPECT_LT((lx - Vec::Ones(14) - gx.transpose() * w).norm(), 1e-12);
  }
}

TEST(Constraints, JacobiansMatchCentralDifferences) {
  expectJacobiansMatchCentralDifferences(
      ConstraintSet(allFamilies(*test::arm()).families(), 7));
}

// Planes on two sites, each row reading its own plane's: one frame per site,
// and the Jacobian, its products and the Gauss-Newton block as for one.
TEST(Constraints, HalfSpacesOnTwoSitesReadAFrameEach) {
  const ArmModel& arm = *test::arm();
  const keys::Site ee{arm.eeSite(), ""}, elbow{mj_name2id(arm.mj(), mjOBJ_SITE, "elbow"), "elbow"};
  const auto planes = std::make_shared<EeHalfSpaces>(
      std::vector<HalfSpace>{{Eigen::Vector3d(0, 0, -1), -0.2, ee},
                             {Eigen::Vector3d(0, 0, 1), 0.5, elbow},
                             {Eigen::Vector3d(0.6, 0.8, 0), 0.5, ee}});
  EXPECT_EQ(planes->sites().size(), 2u);
  const ConstraintSet set({{"ee_half_spaces", planes}}, 7);
  expectJacobiansMatchCentralDifferences(set);
  auto provider = makeDynamicsProvider("analytic", test::arm());
  auto d = provider->createData();
  test::ResidualOnNode on(*planes, *d);
  ResidualData* data = on.data.get();
  EXPECT_EQ(d->frameCount(), 2);
  std::mt19937 rng(2);
  const Vec x = test::randomState(rng, arm), u = Vec::Zero(0);
  provider->kinematics(*d, x.head(7), true);
  const VecRef xr = x, ur = u;
  Mat rx(3, 14), ru(3, 7);
  planes->calc(*data, {xr, ur, *d});
  planes->jacobians(*data, {xr, ur, *d}, rx, ru);
  EXPECT_NEAR(data->r[1], d->frame(1).pos.z() - 0.5, 1e-15);
  CostDerivatives out(14, 7);
  planes->addGaussNewton(*data, {xr, ur, *d}, 0.3, out);
  EXPECT_LT((out.lxx - 0.3 * rx.transpose() * rx).norm(), 1e-12);
  // The echo names the plane's site where it was given.
  EXPECT_FALSE(planes->keys()["planes"][0].contains("site"));
  EXPECT_EQ(planes->keys()["planes"][1]["site"], "elbow");
}

// Each family is a Residual like a cost term's: its products are its dense
// Jacobian's (the set's adjoint product above, and the Gauss-Newton block).
TEST(Constraints, EachFamilysProductsAreItsJacobians) {
  auto provider = makeDynamicsProvider("analytic", test::arm());
  // The half-spaces' site: its frame is computed below, before the families register it.
  auto d = test::eeData(*provider);
  std::mt19937 rng(8);
  const Vec x = test::randomState(rng, *test::arm()), u = Vec::Zero(0);
  provider->kinematics(*d, x.head(7), true);
  const VecRef xr = x, ur = u;
  for (const ConstraintFamily& f : allFamilies(*test::arm()).families()) {
    const Residual& r = *f.residual;
    test::ResidualOnNode on(r, *d);
    ResidualData* data = on.data.get();
    Mat rx(r.size(), 14), ru(r.size(), 7);
    r.calc(*data, {xr, ur, *d});
    r.jacobians(*data, {xr, ur, *d}, rx, ru);
    const Vec g = Vec::Random(r.size());
    CostDerivatives out(14, 7);
    r.addVjp(*data, {xr, ur, *d}, 0.3, g, out);
    r.addGaussNewton(*data, {xr, ur, *d}, 0.3, out);
    EXPECT_LT((out.lx - 0.3 * rx.transpose() * g).norm(), 1e-12) << f.name;
    EXPECT_LT((out.lxx - 0.3 * rx.transpose() * rx).norm(), 1e-12) << f.name;
    EXPECT_EQ(ru.norm() + out.lu.norm() + out.luu.norm(), 0) << f.name;
  }
}

TEST(Constraints, BadSettingsNameTheFamily) {
  auto message = [](const Settings& s) {
    try {
      ConstraintSet set(s.families(), 7);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Settings s = allFamilies(*test::arm());
  s.ee_half_spaces[1].normal = Eigen::Vector3d(0, 2, 0);
  EXPECT_EQ(message(s).rfind("constraints.ee_half_spaces[1]", 0), 0u) << message(s);
  s = allFamilies(*test::arm());
  s.joint_lower_rad[2] = 3;
  EXPECT_EQ(message(s).rfind("constraints.joint_position", 0), 0u) << message(s);
  s = allFamilies(*test::arm());
  s.joint_velocity_rad_s[6] = 0;
  EXPECT_EQ(message(s).rfind("constraints.joint_velocity", 0), 0u) << message(s);
  s.joint_velocity_rad_s = Vec::Ones(6);
  EXPECT_EQ(message(s).rfind("constraints.joint_velocity", 0), 0u) << message(s);
  // Each family once, in the registry's order (a row means the same at every node).
  const std::vector<ConstraintFamily> families = allFamilies(*test::arm()).families();
  EXPECT_THROW(ConstraintSet({families[1], families[0]}, 7), std::invalid_argument);
  EXPECT_THROW(ConstraintSet({families[1], families[1]}, 7), std::invalid_argument);
}

double weightedCost(Ocp& ocp, const std::vector<Vec>& us, const std::vector<Vec>& w) {
  std::vector<Vec> xs(ocp.horizon() + 1);
  const auto data = ocp.createData();
  const double cost = ocp.rollout(*data, us, xs);
  const std::vector<Vec> g = test::constraintValues(ocp, us);
  double penalty = 0;
  for (int k = 1; k <= ocp.horizon(); ++k) penalty += w[k].dot(g[k]);
  return cost + penalty;
}

TEST(Constraints, OcpGradientHookAddsTheConstraintsGradient) {
  OcpSettings settings;
  settings.constraints = allFamilies(*test::arm()).families();
  Ocp ocp(makeDynamicsProvider("analytic", test::arm()), settings);
  for (int k = 0; k <= ocp.horizon(); ++k)
    test::setTarget(ocp, k, test::circleTarget(2.0 + k * ocp.dt()));
  Trajectory t = test::gravityGuess(ocp);
  std::mt19937 rng(5);
  for (Vec& u : t.us) u += 0.05 * test::randomTorque(rng, *test::arm());
  std::vector<Vec> w(ocp.horizon() + 1);
  for (Vec& v : w) v = Vec::Random(ocp.constraints().dim());
  test::FixedWeights hook(ocp, w);
  const auto data = ocp.createData();
  ocp.rollout(*data, t.us, t.xs);
  std::vector<Vec> grad(ocp.horizon(), Vec(7));
  ocp.gradient(*data, t.xs, t.us, grad, &hook);
  const double h = 1e-6;
  double worst = 0, scale = 0;
  for (int k = 0; k < ocp.horizon(); ++k)
    for (int i = 0; i < 7; ++i) {
      std::vector<Vec> plus = t.us, minus = t.us;
      plus[k][i] += h;
      minus[k][i] -= h;
      const double fd = (weightedCost(ocp, plus, w) - weightedCost(ocp, minus, w)) / (2 * h);
      worst = std::max(worst, std::abs(fd - grad[k][i]));
      scale = std::max(scale, std::abs(fd));
    }
  EXPECT_LT(worst, 1e-6 * scale) << "scale " << scale;
}

}  // namespace
}  // namespace mpc
