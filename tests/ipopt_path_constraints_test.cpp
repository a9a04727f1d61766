#include <gtest/gtest.h>

#include <Eigen/QR>

#include "harness/app/config.h"
#include "solvers/registry.h"
#include "tests/constraint_support.h"
#include "tests/harness_support.h"

namespace mpc {
namespace {

class IpoptPathConstraints : public testing::TestWithParam<test::ConstrainedProblem> {};

std::vector<Vec> shootingGradient(const Ocp& ocp, const Trajectory& t, ObjectiveExtension* hook) {
  std::vector<Vec> xs(ocp.horizon() + 1), grad(ocp.horizon(), Vec(ocp.nu()));
  const auto data = ocp.createData();
  ocp.rollout(*data, t.us, xs);
  ocp.gradient(*data, xs, t.us, grad, hook);
  return grad;
}

Vec flat(const std::vector<Vec>& v) {
  Vec out(v.size() * v[0].size());
  for (size_t k = 0; k < v.size(); ++k) out.segment(k * v[0].size(), v[0].size()) = v[k];
  return out;
}

// The KKT conditions of the single-shooting problem min J(U) s.t. g(x_k(U))
// <= 0 at Ipopt's solution, checked with our own derivatives and our own
// multipliers (least squares on the active rows), not Ipopt's: primal
// feasibility, stationarity grad J + G_A^T nu = 0, nu >= 0, nu_i g_i = 0.
TEST_P(IpoptPathConstraints, KktConditionsHoldAtTheConstrainedOptimum) {
  OpenLoopProblem p = test::openLoopAssembled(loadConfig(GetParam().config, GetParam().overrides));
  Ocp& ocp = p.ocp;
  Trajectory t = p.guess;
  const SolveResult r = makeSolver("ipopt")->solve(ocp, t, Budget{300, 0, 1e-10});
  ASSERT_EQ(r.status, SolveStatus::Converged) << r.iterations << " iterations";

  const int N = ocp.horizon(), m = ocp.constraints().dim();
  const std::vector<Vec> g = test::constraintValues(ocp, t.us);
  std::vector<std::pair<int, int>> active;
  double worst = 0;
  for (int k = 1; k <= N; ++k)
    for (int i = 0; i < m; ++i) {
      worst = std::max(worst, g[k][i]);
      if (g[k][i] > -1e-5) active.emplace_back(k, i);
    }
  EXPECT_LE(worst, 1e-6);
  ASSERT_FALSE(active.empty()) << "no constraint binds: the scenario tests nothing";

  const Vec grad = flat(shootingGradient(ocp, t, nullptr));
  Mat G(active.size(), grad.size());
  for (size_t a = 0; a < active.size(); ++a) {
    std::vector<Vec> w(N + 1, Vec::Zero(m));
    w[active[a].first][active[a].second] = 1;
    test::FixedWeights unit(ocp, w);
    G.row(a) = flat(shootingGradient(ocp, t, &unit)) - grad;
  }
  const Vec nu = G.transpose().colPivHouseholderQr().solve(-grad);
  const Vec stationarity = grad + G.transpose() * nu;
  EXPECT_LE(stationarity.lpNorm<Eigen::Infinity>(), 1e-6)
      << "|grad J| " << grad.lpNorm<Eigen::Infinity>() << ", " << active.size() << " active";
  EXPECT_GE(nu.minCoeff(), -1e-6);
  for (size_t a = 0; a < active.size(); ++a)
    EXPECT_LE(std::abs(nu[a] * g[active[a].first][active[a].second]), 1e-6);
  // Without the constraints the optimum is elsewhere: the multipliers matter.
  EXPECT_GT(nu.maxCoeff(), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, IpoptPathConstraints,
                         testing::ValuesIn(test::constrainedProblems()),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace mpc
