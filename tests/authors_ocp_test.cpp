// The default OCP is the authors' (configs/paper-setup.md): their model, the
// contact point, the reaching phase, the terminal weights. The cost of a fixed
// trajectory is computed here by hand from MuJoCo alone (its forward dynamics,
// site position and bias force), with the authors' numbers written out, and
// compared with the OCP's.
#include <gtest/gtest.h>

#include <cmath>

#include "harness/loop/scenario.h"
#include "harness_support.h"
#include "support.h"

namespace mpc {
namespace {

// The paper's q0, written out.
Vec paperQ0() {
  Vec q(7);
  q << 0, 1.0471975511965976, 0, -1.1344640137963142, 0.2, 0.7853981633974483, 0;
  return q;
}

struct HandCost {
  double total = 0;
  Eigen::Vector3d terminal_ee = Eigen::Vector3d::Zero();
};

// J = sum_k dt (w_k/2 |p - p_k|^2 + 0.01/2 |s (x - x_ref)|^2 + 1e-4/2 |u - g(q)|^2)
//     + w_N/2 |p_N - target_N|^2 + 0.01 dt/2 |s (x_N - x_ref)|^2,
// states by semi-implicit Euler on MuJoCo's qacc (no contacts reach the arm here).
HandCost handCost(const ArmModel& arm, const Vec& x0, const std::vector<Vec>& us,
                  const std::vector<Eigen::Vector3d>& targets,
                  const std::vector<double>& tracking_w) {
  const double dt = 0.04, state_w = 0.01, torque_w = 1e-4;
  const int nv = 7, N = static_cast<int>(us.size());
  Vec s(14);
  s << 20, 20, 20, 10, 10, 10, 10, 2, 2, 2, 2, 2, 2, 2;
  Vec x_ref = Vec::Zero(14);
  x_ref.head(7) = paperQ0();
  const mjModel* m = arm.mj();
  MjDataPtr data = arm.makeData();
  mjData* d = data.get();
  HandCost out;
  Vec x = x0;
  for (int k = 0; k <= N; ++k) {
    mju_copy(d->qpos, x.data(), nv);
    mju_copy(d->qvel, x.data() + nv, nv);
    mju_zero(d->ctrl, nv);
    if (k < N) mju_copy(d->ctrl, us[k].data(), nv);
    mj_forward(m, d);
    // The OCP's dynamics are free space: no joint limit or contact may act here.
    EXPECT_EQ(d->nefc, 0) << "node " << k;
    const Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * arm.eeSite());
    const double track = 0.5 * tracking_w[k] * (p - targets[k]).squaredNorm();
    const double reg = 0.5 * s.cwiseProduct(x - x_ref).squaredNorm();
    if (k == N) {
      out.total += track + state_w * dt * reg;
      out.terminal_ee = p;
      break;
    }
    // g(q): the bias force at v = 0.
    Vec g(nv);
    {
      MjDataPtr still = arm.makeData();
      mju_copy(still->qpos, x.data(), nv);
      mj_forward(m, still.get());
      g = Eigen::Map<const Vec>(still->qfrc_bias, nv);
    }
    out.total += dt * (track + state_w * reg + 0.5 * torque_w * (us[k] - g).squaredNorm());
    const Vec a = Eigen::Map<const Vec>(d->qacc, nv);
    x.tail(nv) += dt * a;
    x.head(nv) += dt * x.tail(nv);
  }
  return out;
}

// A fixed trajectory away from the optimum: gravity compensation plus a ramp.
std::vector<Vec> fixedTorques(Ocp& ocp) {
  const auto data = ocp.createData();
  const Vec g = ocp.gravity(*data, paperQ0());
  std::vector<Vec> us;
  for (int k = 0; k < ocp.horizon(); ++k) {
    Vec u = g;
    for (int j = 0; j < 7; ++j) u[j] += 0.02 * (k + 1) * (j % 2 ? -1 : 1);
    us.push_back(u);
  }
  return us;
}

class AuthorsOcp : public ::testing::Test {
 protected:
  AuthorsOcp()
      : config(loadConfig(test::kCircle)),
        assembly(assemble(config)),
        ocp(assembly.dynamics, config.ocp) {
    x0 = Vec::Zero(14);
    x0.head(7) = paperQ0();
    x0[7] = 0.3;  // a moving start, so that the dynamics matter
    ocp.setInitialState(x0);
  }
  double ocpCost(double t) {
    setNodeTargets(ocp, config.task, t);
    std::vector<Vec> xs(ocp.horizon() + 1);
    return ocp.rollout(*data, fixedTorques(ocp), xs);
  }
  Config config;
  Assembly assembly;
  Ocp ocp;
  std::unique_ptr<OcpData> data = ocp.createData();
  Vec x0;
};

TEST_F(AuthorsOcp, DefaultsAreTheAuthorsModelSiteAndTerminalWeights) {
  EXPECT_NE(config.model.find("iiwa14_authors.xml"), std::string::npos);
  EXPECT_EQ(config.ee_site, "ee");
  ASSERT_TRUE(config.paper_weights);
  const CostWeights& w = *config.paper_weights;
  EXPECT_EQ(w.ee_tracking, 30);
  EXPECT_EQ(w.ee_tracking_terminal, 30);
  EXPECT_EQ(w.ee_reaching, 1);
  EXPECT_DOUBLE_EQ(*w.ee_reaching_terminal, 10 * 0.04);
  EXPECT_DOUBLE_EQ(*w.state_reg_terminal, 0.01 * 0.04);
  // The same numbers in the OCP's terms.
  const Term<EePosition> tracking = *ocp.term<EePosition>();
  const Cost& term = ocp.costs()[tracking.index];
  EXPECT_EQ(term.weight(false), 30);
  EXPECT_EQ(term.weight(true), 30);
  EXPECT_EQ(ocp.residual(tracking).reachingWeight(false), 1);
  EXPECT_DOUBLE_EQ(ocp.residual(tracking).reachingWeight(true), 10 * 0.04);
  EXPECT_DOUBLE_EQ(ocp.costs()[ocp.term("state_reg")->index].weight(true), 0.01 * 0.04);
  EXPECT_EQ(config.task.schedule, Schedule::Authors);
}

TEST_F(AuthorsOcp, CostBeforeTheStartEqualsTheHandComputation) {
  const std::vector<Eigen::Vector3d> targets(6, Eigen::Vector3d(0.6, 0, 0.155));
  const HandCost hand =
      handCost(*assembly.arm, x0, fixedTorques(ocp), targets, {1, 1, 1, 1, 1, 0.4});
  EXPECT_NEAR(ocpCost(1.999), hand.total, 1e-9 * hand.total);
}

TEST_F(AuthorsOcp, CostAfterTheStartEqualsTheHandComputation) {
  const double t = 2.5;
  std::vector<Eigen::Vector3d> targets;
  for (int k = 0; k < 5; ++k) targets.push_back(test::circleTarget(t + k * 0.04));
  targets.push_back(test::circleTarget(t + 4 * 0.04));  // the terminal node: node N-1's target
  const HandCost hand =
      handCost(*assembly.arm, x0, fixedTorques(ocp), targets, {30, 30, 30, 30, 30, 30});
  EXPECT_NEAR(ocpCost(t), hand.total, 1e-9 * hand.total);
  // The OCP's end-effector point is MuJoCo's site: the same terminal position.
  EXPECT_LT((data->node(5).dyn->frame(0).pos - hand.terminal_ee).norm(), 1e-12);
}

}  // namespace
}  // namespace mpc
