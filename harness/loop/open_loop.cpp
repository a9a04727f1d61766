#include "harness/loop/open_loop.h"

#include <algorithm>
#include <limits>

#include "harness/loop/build_info.h"
#include "harness/loop/calibration.h"
#include "harness/loop/controller.h"
#include "harness/loop/metrics.h"
#include "harness/loop/scenario.h"
#include "solvers/registry.h"

namespace mpc {

OpenLoopProblem openLoopProblem(const Config& c, const Assembly& a) {
  OpenLoopProblem p{c.task.start_s, Ocp(a.dynamics, c.ocp), {}};
  Vec x0 = Vec::Zero(p.ocp.nx());
  x0.head(p.ocp.nu()) = c.initial_q;
  p.ocp.setInitialState(x0);
  setNodeTargets(p.ocp, c.task, p.t0_s);
  const std::unique_ptr<OcpData> data = p.ocp.createData();
  p.guess = Trajectory::constant(p.ocp, p.ocp.gravity(*data, c.initial_q));
  p.ocp.rollout(*data, p.guess.us, p.guess.xs);
  return p;
}

nlohmann::json compareSolvers(const Config& c, const Assembly& a,
                              const std::vector<std::string>& solvers) {
  for (size_t i = 0; i < solvers.size(); ++i) {
    if (solvers[i].empty()) throw InputError("--solvers: the list has an empty name");
    try {
      solverTypes().at(solvers[i]);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--solvers: ") + e.what());
    }
    if (std::find(solvers.begin(), solvers.begin() + i, solvers[i]) != solvers.begin() + i)
      throw InputError("--solvers: '" + solvers[i] + "' is listed twice");
  }

  // Every solver from the same problem: each solve is a controller's, posed
  // as a calibration's timed solve is (Controller::pose, from a reset
  // solver state), under the budget a closed-loop cycle would have.
  const OpenLoopProblem problem = openLoopProblem(c, a);
  const SampledProblem posed{problem.t0_s, problem.ocp.initialState(), problem.guess};

  nlohmann::json out = {{"t0_s", posed.t_s},
                        {"build", buildInfo()},
                        {"solvers", nlohmann::json::object()}};
  const BudgetConfig& b = c.solver.budget;
  for (const std::string& name : solvers) {
    SolverConfig sc = c.solver;
    sc.name = name;
    sc.params = name == c.solver.name ? c.solver.params : nlohmann::json::object();
    Controller controller(c, a, sc);
    nlohmann::json budget_json = {{"mode", toString(b.mode)}, {"tolerance", b.tolerance}};
    if (b.mode != BudgetMode::Iterations) budget_json["wall_us"] = b.wall_us;
    std::string divergence;
    if (b.mode == BudgetMode::EqualCompute) {
      try {
        const Calibration calibration = calibrateIterations(c, a, sc, {posed});
        controller.setIterations(calibration.iterations);
        budget_json["calibration"] = toJson(calibration);
      } catch (const CalibrationDiverged& e) {
        divergence = e.what();
      }
    }

    // A solver that diverged in its calibration is not solved: no iterations, no costs.
    SolveResult r;
    if (divergence.empty()) {
      budget_json["iterations"] = controller.budget().iterations;
      controller.pose(posed);
      r = controller.solve(controller.budget());
    } else {
      r.status = SolveStatus::Diverged;
      r.initial_cost = r.cost = r.grad_norm = std::numeric_limits<double>::quiet_NaN();
    }
    nlohmann::json iterations = nlohmann::json::array();
    for (const IterationRecord& it : r.trace)
      iterations.push_back({{"cost", finiteOrNull(it.cost)},
                            {"grad_norm", finiteOrNull(it.grad_norm)},
                            {"elapsed_us", it.elapsed_us}});
    nlohmann::json& entry = out["solvers"][name];
    entry = {
        {"iterations", iterations},           {"initial_cost", finiteOrNull(r.initial_cost)},
        {"final_cost", finiteOrNull(r.cost)}, {"final_grad_norm", finiteOrNull(r.grad_norm)},
        {"status", toString(r.status)},       {"elapsed_us", r.elapsed_us},
        {"params", controller.solver().parameters()},
        {"budget", budget_json},
        {"roles", solverRoles(name)}};
    if (!divergence.empty()) entry["divergence"] = divergence;
  }
  return out;
}

}  // namespace mpc
