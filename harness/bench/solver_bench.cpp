// Per-solver microbenchmarks on the paper OCP (configs/circle.json; ddp-box on
// configs/circle-torque-limited.json, agd-al and ddp-al on configs/circle-wall.json,
// whose bounds and table bind in this problem, so that their time per
// iteration includes the constraints'): one iteration of each solver, one
// rollout, the cost derivatives, Ipopt to tolerance, and one plant step.
// Per-iteration benchmarks time a warm solve
// of kIterations from the same starting point and report the time per
// iteration, with counters splitting it into derivatives, algebra and rollout;
// one whose solve stops early (diverges) is reported as an error, not timed.
#include <benchmark/benchmark.h>

#include <string>

#include "harness/app/config.h"
#include "harness/loop/assembly.h"
#include "harness/loop/open_loop.h"
#include "solvers/registry.h"

namespace mpc {
namespace {

constexpr int kIterations = 10;
const int kHorizons[] = {5, 10, 20, 40, 80};
constexpr double kLookAhead_s = 0.2;

// The paper OCP at horizon N with the paper's 0.2 s look-ahead (dt = 0.2 / N:
// the paper's dt = 0.04 at N = 5), tracking the circle from its start, from
// x0 = (q0, 0) with u = g(q0). A fixed dt = 0.04 would make N = 80 a 3.2 s
// open-loop rollout that diverges for the first-order solvers, as the
// authors' AGD does: the per-iteration cost could not be timed.
struct PaperProblem {
  explicit PaperProblem(int horizon, const std::string& config_file = "circle.json")
      : config(loadConfig(std::string(MPC_SOURCE_DIR) + "/configs/" + config_file,
                          {"ocp.horizon=" + std::to_string(horizon),
                           "ocp.dt_s=" + std::to_string(kLookAhead_s / horizon)})),
        assembly(assemble(config)),
        problem(openLoopProblem(config, assembly)),
        ocp(problem.ocp),
        data(ocp.createData()),
        guess(problem.guess) {}
  Config config;
  Assembly assembly;
  OpenLoopProblem problem;
  const Ocp& ocp;
  std::unique_ptr<OcpData> data;  // the passes' (a solver has its own)
  Trajectory& guess;
};

// The constrained solvers time their problems where the constraints bind:
// ddp-box's box QP on the torque-limited circle, agd-al's and ddp-al's
// penalty at the table; without them their iterations are ddp's, agd's and
// ddp-box's.
const char* problemFor(const std::string& name) {
  if (name == "ddp-box") return "circle-torque-limited.json";
  if (name == "agd-al" || name == "ddp-al") return "circle-wall.json";
  return "circle.json";
}

void iteration(benchmark::State& state, const std::string& name, int horizon) {
  PaperProblem problem(horizon, problemFor(name));
  auto solver = makeSolver(name);
  SolveTimes split;
  for (auto _ : state) {
    Trajectory t = problem.guess;
    // Every timed solve is the same computation: what the solver carries over
    // (AGD's moments, DDP's regularisation) would otherwise make later solves
    // differ from the first, and diverge in some and not in others.
    solver->reset();
    const SolveResult& r = solver->solve(problem.ocp, t, Budget{kIterations});
    // A solve that stopped early (diverged, failed) has no time per iteration:
    // its elapsed time is a partial iteration plus the recovery rollouts.
    if (r.iterations < kIterations) {
      state.SkipWithError((std::string(toString(r.status)) + " after " +
                           std::to_string(r.iterations) + " of " + std::to_string(kIterations) +
                           " iterations: no time per iteration")
                              .c_str());
      return;
    }
    state.SetIterationTime(r.elapsed_us * 1e-6 / r.iterations);
    const double per = 1.0 / r.iterations;
    split.derivatives_us += r.times.derivatives_us * per;
    split.algebra_us += r.times.algebra_us * per;
    split.rollout_us += r.times.rollout_us * per;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["derivatives_us"] = split.derivatives_us / n;
  state.counters["algebra_us"] = split.algebra_us / n;
  state.counters["rollout_us"] = split.rollout_us / n;
}

void rollout(benchmark::State& state, int horizon) {
  PaperProblem problem(horizon);
  Trajectory& t = problem.guess;
  for (auto _ : state) benchmark::DoNotOptimize(problem.ocp.rollout(*problem.data, t.us, t.xs));
}

void costDerivatives(benchmark::State& state) {
  PaperProblem problem(5);
  const Ocp& ocp = problem.ocp;
  OcpData& data = *problem.data;
  ocp.calcDiff(data, problem.guess.xs, problem.guess.us, true);
  for (auto _ : state) {
    ocp.costDerivatives(data, 0, problem.guess.xs[0], problem.guess.us[0], true);
    benchmark::DoNotOptimize(data.node(0).lxx.data());
  }
}

void ipoptSolve(benchmark::State& state, int horizon) {
  PaperProblem problem(horizon);
  auto solver = makeSolver("ipopt");
  int iterations = 0;
  for (auto _ : state) {
    Trajectory t = problem.guess;
    iterations = solver->solve(problem.ocp, t, Budget{1000, 0, 1e-8}).iterations;
  }
  state.counters["ipopt_iterations"] = iterations;
}

void plantStep(benchmark::State& state) {
  PaperProblem problem(5);
  const mjModel* m = problem.assembly.arm->mj();
  MjDataPtr d = problem.assembly.arm->makeData();
  Eigen::Map<Vec>(d->qpos, m->nq) = problem.config.initial_q;
  Eigen::Map<Vec>(d->ctrl, m->nu) = problem.guess.us[0];
  for (auto _ : state) mj_step(m, d.get());
}

const bool registered = [] {
  for (const std::string& name : solverNames()) {
    if (name == "ipopt") continue;
    for (int n : kHorizons)
      benchmark::RegisterBenchmark(("iteration/" + name + "/N:" + std::to_string(n)).c_str(),
                                   iteration, name, n)
          ->UseManualTime()
          ->Unit(benchmark::kMicrosecond);
  }
  for (int n : kHorizons)
    benchmark::RegisterBenchmark(("rollout/N:" + std::to_string(n)).c_str(), rollout, n)
        ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("cost_derivatives", costDerivatives)->Unit(benchmark::kMicrosecond);
  for (int n : {5, 20})
    benchmark::RegisterBenchmark(("ipopt_solve/N:" + std::to_string(n)).c_str(), ipoptSolve, n)
        ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("plant_step", plantStep)->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
}  // namespace mpc
