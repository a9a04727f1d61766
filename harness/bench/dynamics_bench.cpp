// Per-node cost of every dynamics provider on the iiwa: calc (values) and
// calcDiff (values and derivatives), at one fixed, seeded random state.
#include <benchmark/benchmark.h>

#include <random>
#include <stdexcept>
#include <string>

#include "problems/dynamics.h"

namespace mpc {
namespace {

struct Node {
  std::shared_ptr<const ArmModel> arm;
  Vec x, u;
};

// q within the joint ranges, |v| <= 1 rad/s, torques within the ctrlrange.
const Node& node() {
  static const Node node = [] {
    Node n;
    n.arm = ArmModel::load(std::string(MPC_SOURCE_DIR) + "/problems/models/iiwa14.xml");
    const mjModel* m = n.arm->mj();
    const int nv = n.arm->nv();
    std::mt19937 rng(7);
    const auto uniform = [&](double lo, double hi) {
      return std::uniform_real_distribution<>(lo, hi)(rng);
    };
    n.x.resize(2 * nv);
    n.u.resize(nv);
    for (int j = 0; j < m->njnt; ++j)
      n.x[m->jnt_dofadr[j]] = uniform(m->jnt_range[2 * j], m->jnt_range[2 * j + 1]);
    for (int k = 0; k < nv; ++k) {
      n.x[nv + k] = uniform(-1, 1);
      n.u[k] = uniform(n.arm->torqueLower()[k], n.arm->torqueUpper()[k]);
    }
    return n;
  }();
  return node;
}

void perNode(benchmark::State& state, const std::string& provider_name, bool derivatives) {
  std::unique_ptr<DynamicsProvider> provider;
  try {
    provider = makeDynamicsProvider(provider_name, node().arm);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  auto data = provider->createData();
  const Node& n = node();
  const double dt = 0.01;
  for (auto _ : state) {
    if (derivatives)
      provider->calcDiff(*data, n.x, n.u, dt);
    else
      provider->calc(*data, n.x, n.u, dt);
    benchmark::DoNotOptimize(data->x_next.data());
    benchmark::ClobberMemory();
  }
}

const bool registered = [] {
  for (const char* name : kDynamicsProviderNames) {
    benchmark::RegisterBenchmark(("dynamics/" + std::string(name)).c_str(), perNode,
                                 std::string(name), false);
    benchmark::RegisterBenchmark(("derivatives/" + std::string(name)).c_str(), perNode,
                                 std::string(name), true);
  }
  return true;
}();

}  // namespace
}  // namespace mpc
