#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "problems/costs/ee_orientation.h"
#include "problems/costs/terms.h"
#include "support.h"

namespace mpc {
namespace {

// Central differences of node k's cost dt l(x, u) in x and u.
void costFd(Ocp& ocp, int k, const Vec& x, const Vec& u, Vec& lx, Vec& lu) {
  const double h = 1e-6;
  Vec x_next(ocp.nx()), xp = x, up = u;
  lx.resize(ocp.nx());
  lu.resize(ocp.nu());
  const auto data = ocp.createData();
  for (int i = 0; i < ocp.nx(); ++i) {
    xp[i] = x[i] + h;
    const double plus = ocp.step(*data, k, xp, u, x_next);
    xp[i] = x[i] - h;
    lx[i] = (plus - ocp.step(*data, k, xp, u, x_next)) / (2 * h);
    xp[i] = x[i];
  }
  for (int i = 0; i < ocp.nu(); ++i) {
    up[i] = u[i] + h;
    const double plus = ocp.step(*data, k, x, up, x_next);
    up[i] = u[i] - h;
    lu[i] = (plus - ocp.step(*data, k, x, up, x_next)) / (2 * h);
    up[i] = u[i];
  }
}

TEST(Ocp, CostGradientsMatchCentralDifferences) {
  Ocp ocp = test::paperOcp();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Vec> xs(ocp.horizon() + 1, test::randomState(rng, ocp.dynamics().model()));
    std::vector<Vec> us(ocp.horizon(), test::randomTorque(rng, ocp.dynamics().model()));
    const auto data = ocp.createData();
    ocp.calcDiff(*data, xs, us, true);
    Vec lx, lu;
    costFd(ocp, 0, xs[0], us[0], lx, lu);
    EXPECT_LT(test::relativeError(data->node(0).lx, lx), 1e-6);
    EXPECT_LT(test::relativeError(data->node(0).lu, lu), 1e-6);
  }
}

TEST(Ocp, GaussNewtonBlocksAreExactWhereTheCostIsQuadratic) {
  // l is quadratic in u and in v, so luu, lux and the vv block are exact second derivatives.
  Ocp ocp = test::paperOcp();
  std::mt19937 rng(4);
  std::vector<Vec> xs(ocp.horizon() + 1, test::randomState(rng, ocp.dynamics().model()));
  std::vector<Vec> us(ocp.horizon(), test::randomTorque(rng, ocp.dynamics().model()));
  const auto data = ocp.createData();
  ocp.calcDiff(*data, xs, us, true);
  const Mat luu_gn = data->node(0).luu, lux_gn = data->node(0).lux, lxx_gn = data->node(0).lxx;
  const double h = 1e-5;
  Mat luu(ocp.nu(), ocp.nu()), lux(ocp.nu(), ocp.nx()), lxx_vv(ocp.nu(), ocp.nu());
  const int n = ocp.nu();
  for (int i = 0; i < ocp.nx() + ocp.nu(); ++i) {
    auto xp = xs, xm = xs;
    auto up = us, um = us;
    if (i < ocp.nx()) {
      xp[0][i] += h;
      xm[0][i] -= h;
    } else {
      up[0][i - ocp.nx()] += h;
      um[0][i - ocp.nx()] -= h;
    }
    ocp.calcDiff(*data, xp, up, false);
    const Vec lu_p = data->node(0).lu, lx_p = data->node(0).lx;
    ocp.calcDiff(*data, xm, um, false);
    const Vec dlu = (lu_p - data->node(0).lu) / (2 * h);
    const Vec dlx = (lx_p - data->node(0).lx) / (2 * h);
    if (i < ocp.nx()) lux.col(i) = dlu;
    else luu.col(i - ocp.nx()) = dlu;
    if (i >= n && i < 2 * n) lxx_vv.col(i - n) = dlx.tail(n);
  }
  EXPECT_LT(test::relativeError(luu_gn, luu), 1e-6);
  EXPECT_LT(test::relativeError(lux_gn, lux), 1e-6);
  EXPECT_LT(test::relativeError(lxx_gn.bottomRightCorner(n, n), lxx_vv), 1e-6);
  EXPECT_TRUE(lxx_gn.isApprox(lxx_gn.transpose()));
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Mat>(lxx_gn).eigenvalues().minCoeff(), -1e-12);
}

// The paper OCP at N = 10, dt = 0.02 and a rolled-out trajectory near the
// gravity guess.
struct Rolled {
  explicit Rolled(const char* provider) : ocp(test::paperOcp(provider, 10, 0.02)) {
    t = test::gravityGuess(ocp);
    std::mt19937 rng(5);
    for (Vec& u : t.us) u += 0.1 * test::randomTorque(rng, ocp.dynamics().model());
    const auto data = ocp.createData();
    ocp.rollout(*data, t.us, t.xs);
  }
  Ocp ocp;
  Trajectory t;
};

std::vector<Vec> calcDiffGradient(Ocp& ocp, const std::vector<Vec>& xs,
                                  const std::vector<Vec>& us) {
  const auto data = ocp.createData();
  ocp.calcDiff(*data, xs, us, false);
  std::vector<Vec> grad(ocp.horizon(), Vec(ocp.nu()));
  ocp.gradientOverCalcDiff(*data, grad, xs);
  return grad;
}

Vec stacked(const std::vector<Vec>& grad) {
  Vec all(grad.size() * grad[0].size());
  const Eigen::Index n = grad[0].size();
  for (std::size_t k = 0; k < grad.size(); ++k) all.segment(k * n, n) = grad[k];
  return all;
}

// dJ/dU at us by central differences of the rolled-out cost.
Vec rolledOutCostGradientFd(Ocp& ocp, const std::vector<Vec>& us) {
  const double h = 1e-5;
  std::vector<Vec> xs(ocp.horizon() + 1);
  std::vector<Vec> fd(ocp.horizon(), Vec(ocp.nu()));
  const auto data = ocp.createData();
  for (int k = 0; k < ocp.horizon(); ++k)
    for (int i = 0; i < ocp.nu(); ++i) {
      auto perturbed = us;
      perturbed[k][i] += h;
      const double plus = ocp.rollout(*data, perturbed, xs);
      perturbed[k][i] -= 2 * h;
      fd[k][i] = (plus - ocp.rollout(*data, perturbed, xs)) / (2 * h);
    }
  return stacked(fd);
}

// Both adjoint gradients of ocp at its rollout of us against finite differences.
void expectAdjointGradientsMatchFiniteDifferences(Ocp& ocp, const std::vector<Vec>& us,
                                                  const std::string& provider,
                                                  const std::string& what) {
  const auto data = ocp.createData();
  std::vector<Vec> xs(ocp.horizon() + 1);
  ocp.rollout(*data, us, xs);
  std::vector<Vec> products(ocp.horizon(), Vec(ocp.nu()));
  ocp.gradient(*data, xs, us, products);
  const std::vector<Vec> jacobians = calcDiffGradient(ocp, xs, us);
  const Vec fd = rolledOutCostGradientFd(ocp, us);
  // mujoco-fd's forward differences carry O(eps) error into the adjoint.
  const double tolerance = provider == "analytic" ? 1e-6 : 1e-3;
  EXPECT_LT(test::relativeError(stacked(jacobians), fd), tolerance) << what;
  EXPECT_LT(test::relativeError(stacked(products), fd), tolerance) << what;
}

TEST(Ocp, AdjointGradientsMatchFiniteDifferencesOfTheRolledOutCost) {
  for (const char* provider : {"analytic", "mujoco-fd"}) {
    Rolled r(provider);
    expectAdjointGradientsMatchFiniteDifferences(r.ocp, r.t.us, provider, provider);
  }
}

TEST(Ocp, EachCostTermsAdjointGradientMatchesFiniteDifferencesOnItsOwn) {
  // Near the gravity guess the torque term is a small part of the paper's
  // gradient (1e-6 to 1e-5 of it, with the state weights), so the test above
  // sees a bug in it by a small margin over its bound of 1e-6 or not at all,
  // and mujoco-fd's bound of 1e-3 never. On its own a term's error is the
  // whole error, measured: 1 with the torque term's gradient dropped, 0.95
  // with it left out of the products' gradient, 0.14 with its q-part
  // (-dg/dq^T lu) left out of calcDiff's lx.
  enum Term { Tracking, State, Torque };
  const char* const names[] = {"tracking", "state regularisation", "torque regularisation"};
  for (const char* provider : {"analytic", "mujoco-fd"}) {
    const std::vector<Vec> us = Rolled(provider).t.us;
    for (Term term : {Tracking, State, Torque}) {
      CostWeights w;
      if (term != Tracking) w.ee_tracking = w.ee_tracking_terminal = 0;
      if (term != State) {
        w.state_reg = 0;
        w.state_reg_terminal = 0.0;
      }
      if (term != Torque) w.torque_reg = 0;
      std::shared_ptr<const DynamicsProvider> dynamics =
          makeDynamicsProvider(provider, test::arm());
      Ocp ocp(dynamics, test::paperSettings(*dynamics, w, 10, 0.02));
      for (int k = 0; k <= ocp.horizon(); ++k)
        test::setTarget(ocp, k, test::circleTarget(2.0 + k * 0.02));
      expectAdjointGradientsMatchFiniteDifferences(ocp, us, provider,
                                                   std::string(provider) + ", " + names[term]);
    }
  }
}

// The orientation term on, in the full cost and on its own, on the iiwa and
// the Panda: each node's reference a rotation of 0.2 + 0.1 k rad from the
// site's orientation at x_ref.
TEST(Ocp, AdjointGradientsWithTheOrientationTermMatchFiniteDifferences) {
  for (const char* model : {"iiwa14", "panda"})
    for (const char* provider : {"analytic", "mujoco-fd"})
      for (bool alone : {false, true}) {
        const auto arm =
            ArmModel::load(std::string(MPC_SOURCE_DIR) + "/problems/models/" + model + ".xml");
        CostWeights w;
        w.ee_orientation = 2;
        if (alone) {
          w.ee_tracking = w.ee_tracking_terminal = w.state_reg = w.torque_reg = 0;
          w.state_reg_terminal = 0.0;
        }
        std::shared_ptr<const DynamicsProvider> dynamics = makeDynamicsProvider(provider, arm);
        Ocp ocp(dynamics, test::paperSettings(*dynamics, w, 10, 0.02));
        const Term<EeOrientation> orientation = *ocp.term<EeOrientation>();
        const Eigen::Quaterniond start = ocp.termParams(orientation, 0).reference();
        for (int k = 0; k <= ocp.horizon(); ++k) {
          test::setTarget(ocp, k, test::circleTarget(2.0 + k * 0.02));
          const Eigen::AngleAxisd turn(0.2 + 0.1 * k, Eigen::Vector3d(1, -2, 0.5).normalized());
          ocp.termParams(orientation, k).setReference(start * Eigen::Quaterniond(turn));
        }
        Trajectory t = test::gravityGuess(ocp);
        std::mt19937 rng(9);
        for (Vec& u : t.us) u += 0.1 * test::randomTorque(rng, *arm);
        expectAdjointGradientsMatchFiniteDifferences(
            ocp, t.us, provider,
            std::string(model) + ", " + provider + (alone ? ", the term alone" : ", full cost"));
      }
}

// The products' gradient is the Jacobians' one, whether the nodes hold the
// dynamics values at the point (after its rollout) or at another one.
TEST(Ocp, ProductGradientMatchesTheCalcDiffGradient) {
  for (const char* provider : {"analytic", "mujoco-fd"}) {
    Rolled r(provider);
    Ocp& ocp = r.ocp;
    std::vector<Vec> grad(ocp.horizon(), Vec(ocp.nu()));
    const auto data = ocp.createData();
    const double norm = ocp.gradient(*data, r.t.xs, r.t.us, grad);
    const Vec expected = stacked(calcDiffGradient(ocp, r.t.xs, r.t.us));
    EXPECT_LT(test::relativeError(stacked(grad), expected), 1e-10) << provider;
    EXPECT_NEAR(norm, expected.norm(), 1e-10 * expected.norm()) << provider;

    // Not a rollout: each node at its own random state, the nodes' data still
    // at the trajectory's.
    ocp.rollout(*data, r.t.us, r.t.xs);
    std::mt19937 rng(8);
    std::vector<Vec> xs = r.t.xs;
    for (Vec& x : xs) x = test::randomState(rng, ocp.dynamics().model());
    ocp.gradient(*data, xs, r.t.us, grad);
    EXPECT_LT(test::relativeError(stacked(grad), stacked(calcDiffGradient(ocp, xs, r.t.us))),
              1e-10)
        << provider;
  }
}

TEST(Ocp, GradientOrCostDerivativesBeforeCalcDiffIsALogicError) {
  Ocp ocp = test::paperOcp();
  std::vector<Vec> grad(ocp.horizon(), Vec(ocp.nu()));
  Trajectory t = test::gravityGuess(ocp);
  const auto data = ocp.createData();
  EXPECT_THROW(ocp.gradientOverCalcDiff(*data, grad, t.xs), std::logic_error);
  EXPECT_THROW(ocp.costDerivatives(*data, 0, t.xs[0], t.us[0], true), std::logic_error);
  // The product gradient overwrites the lx and lu gradientOverCalcDiff would read.
  ocp.rollout(*data, t.us, t.xs);
  ocp.calcDiff(*data, t.xs, t.us, false);
  ocp.costDerivatives(*data, 0, t.xs[0], t.us[0], true);
  ocp.gradient(*data, t.xs, t.us, grad);
  EXPECT_THROW(ocp.gradientOverCalcDiff(*data, grad, t.xs), std::logic_error);
  EXPECT_THROW(ocp.costDerivatives(*data, 0, t.xs[0], t.us[0], true), std::logic_error);
}

TEST(Ocp, NonFiniteInitialStateIsRejected) {
  Ocp ocp = test::paperOcp();
  Vec x0 = ocp.initialState();
  x0[3] = std::nan("");
  EXPECT_THROW(ocp.setInitialState(x0), std::invalid_argument);
}

TEST(Ocp, BadSettingsNameTheKey) {
  OcpSettings bad;
  bad.horizon = 0;
  try {
    Ocp(makeDynamicsProvider("analytic", test::arm()), bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ocp.horizon"), std::string::npos);
  }
  bad.horizon = 5;
  bad.dt_s = -1;
  EXPECT_THROW(Ocp(makeDynamicsProvider("analytic", test::arm()), bad), std::invalid_argument);
}

TEST(Ocp, ZeroTrackingWeightLeavesOnlyRegularisation) {
  Ocp ocp = test::paperOcp();
  const Vec x0 = ocp.initialState();
  const auto data = ocp.createData();
  const Vec g = ocp.gravity(*data, x0.head(ocp.nu()));
  const int tracking = ocp.term("ee_tracking")->index;
  const int state = ocp.term("state_reg")->index, torque = ocp.term("torque_reg")->index;
  test::setTarget(ocp, 0, test::circleTarget(2.5));
  const TermValues on = ocp.runningTerms(*data, x0, g);
  ocp.setWeight(TermId{tracking}, 0, ocp.weight(TermId{tracking}, 0) / 2);
  const TermValues half = ocp.runningTerms(*data, x0, g);
  ocp.setWeight(TermId{tracking}, 0, 0);
  const TermValues off = ocp.runningTerms(*data, x0, g);
  EXPECT_GT(on[tracking], 0);
  EXPECT_DOUBLE_EQ(half[tracking], on[tracking] / 2);
  EXPECT_EQ(off[tracking], 0);
  EXPECT_NEAR(off[state], 0, 1e-15);   // x0 = x_ref
  EXPECT_NEAR(off[torque], 0, 1e-15);  // u = g(q0)
  EXPECT_EQ(off.total(), off[state] + off[torque]);
}

// The paper's weights list the orientation term only when its weight is > 0.
std::shared_ptr<const DynamicsProvider> analytic() {
  return makeDynamicsProvider("analytic", test::arm());
}
Ocp withOrientation(double weight) {
  const auto dynamics = analytic();
  CostWeights w;
  w.ee_orientation = weight;
  return Ocp(dynamics, test::paperSettings(*dynamics, w));
}

TEST(Ocp, TheOrientationTermIsOffByDefaultAndItsRotationComputedOnlyWhereItIsOn) {
  Ocp plain = test::paperOcp();
  EXPECT_FALSE(plain.term<EeOrientation>());
  const auto plain_data = plain.createData();
  for (int k = 0; k <= plain.horizon(); ++k) {
    ASSERT_EQ(plain_data->node(k).dyn->frameCount(), 1) << "node " << k;
    EXPECT_FALSE(plain_data->node(k).dyn->frame(0).rotation) << "node " << k;
  }
  Ocp ocp = withOrientation(1.5);
  const Term<EeOrientation> orientation = *ocp.term<EeOrientation>();
  for (int k = 0; k <= ocp.horizon(); ++k) {
    EXPECT_EQ(ocp.weight(orientation, k), 1.5);
    if (k != 2) ocp.setWeight(orientation, k, 0);
  }
  // The tracking and the orientation term read one frame, the ee site's.
  const auto data = ocp.createData();
  for (int k = 0; k <= ocp.horizon(); ++k) {
    ASSERT_EQ(data->node(k).dyn->frameCount(), 1) << "node " << k;
    EXPECT_EQ(data->node(k).dyn->frame(0).rotation, k == 2) << "node " << k;
  }
  // A data made before the change follows it at its next pass.
  ocp.setWeight(orientation, 2, 0);
  Trajectory t = test::gravityGuess(ocp);
  ocp.rollout(*data, t.us, t.xs);
  EXPECT_FALSE(data->node(2).dyn->frame(0).rotation);
}

// Terms on two sites, the elbow's and the ee site's: a node holds a frame
// per site (the ee site's, with its rotation, shared by two terms), and the
// adjoint gradients match finite differences with the elbow's term in the
// cost and alone (the others switched off, the rotation with them).
TEST(Ocp, TermsOnTwoSitesShareAFramePerSiteAndTheirGradientsMatchFiniteDifferences) {
  const auto dynamics = analytic();
  OcpSettings s;
  s.horizon = 10;
  s.dt_s = 0.02;
  s.x_ref = Vec::Zero(14);
  s.x_ref.head(7) = paperInitialConfiguration();
  const Vec state_w = paperStateWeights(), none;
  const nlohmann::json entries = {
      {{"type", "ee_position"}, {"name", "elbow"}, {"site", "elbow"}, {"weight", 30}},
      {{"type", "state_reg"}, {"weight", 0.01}},
      {{"type", "ee_position"}, {"name", "hand"}, {"weight", 10}},
      {{"type", "ee_orientation"}, {"weight", 2}}};
  for (size_t i = 0; i < entries.size(); ++i) {
    Params entry(entries[i], "ocp.costs[" + std::to_string(i) + "]");
    s.costs.push_back(parseTerm(entry, {*dynamics, s.x_ref, s.dt_s, state_w, none}));
  }
  Ocp ocp(dynamics, s);
  const int elbow = mj_name2id(test::arm()->mj(), mjOBJ_SITE, "elbow");
  for (int k = 0; k <= ocp.horizon(); ++k) {
    const auto data = ocp.createData();
    const DynamicsData& d = *data->node(k).dyn;
    ASSERT_EQ(d.frameCount(), 2) << "node " << k;
    EXPECT_EQ(d.frame(0).site, elbow);
    EXPECT_FALSE(d.frame(0).rotation);
    EXPECT_EQ(d.frame(1).site, test::arm()->eeSite());
    EXPECT_TRUE(d.frame(1).rotation);
  }
  // The task's targets go to the list's first ee_position term, the elbow's.
  const Term<EePosition> hand{{*ocp.term("hand")}};
  for (int k = 0; k <= ocp.horizon(); ++k) {
    test::setTarget(ocp, k, Eigen::Vector3d(0.3, 0.1, 0.6));
    ocp.termParams(hand, k).target = test::circleTarget(2.0 + k * 0.02);
  }
  Trajectory t = test::gravityGuess(ocp);
  std::mt19937 rng(4);
  for (Vec& u : t.us) u += 0.1 * test::randomTorque(rng, *test::arm());
  expectAdjointGradientsMatchFiniteDifferences(ocp, t.us, "analytic", "the whole list");
  for (const char* other : {"state_reg", "hand", "ee_orientation"})
    for (int k = 0; k <= ocp.horizon(); ++k) ocp.setWeight(*ocp.term(other), k, 0);
  const auto data = ocp.createData();
  EXPECT_FALSE(data->node(0).dyn->frame(1).rotation);
  expectAdjointGradientsMatchFiniteDifferences(ocp, t.us, "analytic", "the elbow's term alone");
}

// The default reference is the site's orientation at x_ref, so the term is
// zero there; a rotation of a about the site's own z axis costs w/2 a^2.
TEST(Ocp, OrientationReferenceDefaultsToTheSitesAtXRef) {
  Ocp ocp = withOrientation(3);
  const Term<EeOrientation> orientation = *ocp.term<EeOrientation>();
  const Vec x_ref = ocp.settings().x_ref;
  const auto data = ocp.createData();
  const Vec g = ocp.gravity(*data, x_ref.head(ocp.nu()));
  EXPECT_NEAR(ocp.runningTerms(*data, x_ref, g)[orientation.index], 0, 1e-28);
  const Eigen::AngleAxisd about_z(0.4, Eigen::Vector3d::UnitZ());
  const Eigen::Quaterniond turned =
      ocp.termParams(orientation, 0).reference() * Eigen::Quaterniond(about_z);
  // Normalised by setReference.
  ocp.termParams(orientation, 0).setReference(Eigen::Quaterniond(2 * turned.coeffs()));
  EXPECT_NEAR(ocp.termParams(orientation, 0).reference().norm(), 1, 1e-15);
  EXPECT_NEAR(ocp.runningTerms(*data, x_ref, g)[orientation.index], 0.5 * 3 * 0.4 * 0.4, 1e-12);
  EXPECT_THROW(ocp.termParams(orientation, 0).setReference(Eigen::Quaterniond(0, 0, 0, 0)),
               std::invalid_argument);
  EXPECT_THROW(ocp.termParams(orientation, ocp.horizon() + 1), std::invalid_argument);
}

TEST(Ocp, TermsAreReweightedPerNodeAndTheTorqueTermHasNoTerminalPart) {
  Ocp ocp = test::paperOcp();
  const std::vector<std::string> paper = {"state_reg", "ee_tracking", "torque_reg"};
  ASSERT_EQ(ocp.costs().size(), static_cast<int>(paper.size()));
  for (size_t i = 0; i < paper.size(); ++i) EXPECT_EQ(ocp.costs().index(paper[i]), int(i));
  EXPECT_FALSE(ocp.term("ee_trackin"));
  const TermId state = *ocp.term("state_reg"), torque = *ocp.term("torque_reg");
  const int tracking = ocp.term("ee_tracking")->index;
  const Vec x = ocp.initialState();
  const auto data = ocp.createData();
  Vec u = ocp.gravity(*data, x.head(ocp.nu()));
  u[0] += 1;
  const TermValues before = ocp.runningTerms(*data, x, u);
  ocp.setWeight(torque, 0, 2 * ocp.weight(torque, 0));
  ocp.setWeight(state, 0, 0);
  const TermValues after = ocp.runningTerms(*data, x, u);
  EXPECT_DOUBLE_EQ(after[torque.index], 2 * before[torque.index]);
  EXPECT_EQ(after[state.index], 0);
  EXPECT_EQ(after[tracking], before[tracking]);
  EXPECT_EQ(ocp.weight(torque, ocp.horizon()), 0);
  EXPECT_THROW(ocp.setWeight(torque, ocp.horizon(), 1), std::invalid_argument);
  EXPECT_THROW(ocp.setWeight(state, 1, -1), std::invalid_argument);
  EXPECT_THROW(ocp.setWeight(TermId{7}, 1, 1), std::invalid_argument);
  EXPECT_NO_THROW(ocp.setWeight(state, ocp.horizon(), 1));
}

}  // namespace
}  // namespace mpc
