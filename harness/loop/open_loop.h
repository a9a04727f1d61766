// One OCP solve per solver from the same initial guess: the convergence
// curves behind the paper's per-iteration comparison.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/loop/assembly.h"
#include "harness/loop/settings.h"
#include "solvers/solver.h"

namespace mpc {

// The problem is the paper's initial condition: x0 = (initial_q, 0), u = g(q0)
// on every node, the nodes set by the task's schedule at t0 = task.start_s
// (the first cycle of the circle), the problem behind the costs
// configs/paper-setup.md quotes for Crocoddyl's DDP and the authors' AGD.

struct OpenLoopProblem {
  double t0_s;
  Ocp ocp;
  Trajectory guess;  // u = g(q0) on every node, rolled out
};
// The problem above, built from the config and its assembly (the solve study and the
// microbenchmarks time the same one).
OpenLoopProblem openLoopProblem(const Config& config, const Assembly& assembly);

// {"t0_s", "build", "solvers": {solver name: {iterations: [{cost,
// grad_norm, elapsed_us}], initial_cost, final_cost, status, roles, ...}}}
// (mpcbench solve adds the config's echo and stamps it kind "solve"). The config's
// solver.params go to solver.name; the other solvers get their defaults.
// Throws InputError naming --solvers on an unknown or repeated name.
nlohmann::json compareSolvers(const Config& config, const Assembly& assembly,
                              const std::vector<std::string>& solvers);

}  // namespace mpc
