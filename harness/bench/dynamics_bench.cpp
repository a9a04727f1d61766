// Per-node cost of every dynamics provider on the iiwa, at fixed, seeded
// random states: calc (values), calcDiff (values and derivatives), vjp (values
// and the adjoint's vector-Jacobian products, on data that holds another
// state, so nothing is reused) and vjp_reused (the products alone: what the
// adjoint pays after a rollout left the values in the data).
#include <benchmark/benchmark.h>

#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "problems/dynamics.h"

namespace mpc {
namespace {

// A step's arguments and the adjoints a vjp takes.
struct Node {
  Vec x, u, lambda, rho;
};
struct Nodes {
  std::shared_ptr<const ArmModel> arm;
  Node node[2];  // vjp alternates between them
};

// q within the joint ranges, |v| <= 1 rad/s, torques within the ctrlrange,
// adjoints of unit scale.
const Nodes& nodes() {
  static const Nodes nodes = [] {
    Nodes ns;
    ns.arm = ArmModel::load(std::string(MPC_SOURCE_DIR) + "/problems/models/iiwa14_authors.xml");
    const mjModel* m = ns.arm->mj();
    const int nv = ns.arm->nv();
    std::mt19937 rng(7);
    const auto uniform = [&](double lo, double hi) {
      return std::uniform_real_distribution<>(lo, hi)(rng);
    };
    for (Node& n : ns.node) {
      n.x.resize(2 * nv);
      n.u.resize(nv);
      for (int j = 0; j < m->njnt; ++j)
        n.x[m->jnt_dofadr[j]] = uniform(m->jnt_range[2 * j], m->jnt_range[2 * j + 1]);
      for (int k = 0; k < nv; ++k) {
        n.x[nv + k] = uniform(-1, 1);
        n.u[k] = uniform(ns.arm->torqueLower()[k], ns.arm->torqueUpper()[k]);
      }
      n.lambda.resize(2 * nv);
      n.rho.resize(nv);
      for (double& l : n.lambda) l = uniform(-1, 1);
      for (double& r : n.rho) r = uniform(-1, 1);
    }
    return ns;
  }();
  return nodes;
}

enum class Work { Values, Derivatives, Products, ReusedProducts };

void perNode(benchmark::State& state, const std::string& provider_name, Work work) {
  std::unique_ptr<DynamicsProvider> provider;
  try {
    provider = makeDynamicsProvider(provider_name, nodes().arm);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  auto data = provider->createData();
  // The frame an OCP node of the paper's cost has.
  data->addFrame(nodes().arm->eeSite(), false);
  const Node& n = nodes().node[0];
  const double dt = 0.01;
  Vec out_x(n.x.size()), out_u(n.u.size());
  if (work == Work::ReusedProducts) provider->calc(*data, n.x, n.u, dt);
  int i = 0;
  for (auto _ : state) {
    switch (work) {
      case Work::Values:
        provider->calc(*data, n.x, n.u, dt);
        break;
      case Work::Derivatives:
        provider->calcDiff(*data, n.x, n.u, dt);
        break;
      case Work::Products: {
        const Node& m = nodes().node[i++ & 1];
        provider->vjp(*data, m.x, m.u, dt, m.lambda, m.rho, out_x, out_u);
        break;
      }
      case Work::ReusedProducts:
        provider->vjp(*data, n.x, n.u, dt, n.lambda, n.rho, out_x, out_u);
        break;
    }
    benchmark::DoNotOptimize(data->x_next.data());
    benchmark::DoNotOptimize(out_x.data());
    benchmark::ClobberMemory();
  }
}

const bool registered = [] {
  const std::pair<const char*, Work> kinds[] = {{"dynamics/", Work::Values},
                                                {"derivatives/", Work::Derivatives},
                                                {"vjp/", Work::Products},
                                                {"vjp_reused/", Work::ReusedProducts}};
  for (const std::string& name : dynamicsProviders().names())
    for (const auto& [prefix, work] : kinds)
      benchmark::RegisterBenchmark((prefix + name).c_str(), perNode, name, work);
  return true;
}();

}  // namespace
}  // namespace mpc
