// Name -> factory for every solver, so the harness and benchmarks never
// include a concrete solver.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "solvers/solver.h"

namespace mpc {

std::vector<std::string> solverNames();
// What a solver is for, declared beside its registry entry (solvers/registry.cpp):
// "reference" (solved to convergence, the others' yardstick), "handles_constraints"
// (the constraints.* families), "handles_control_bounds" (constraints.torque).
// mpcbench list --json and the result files carry them, so no script keeps
// a list of names. Throws std::invalid_argument for an unknown solver.
std::vector<std::string> solverRoles(const std::string& name);
// Throws std::invalid_argument listing the valid names, or naming a bad parameter.
std::unique_ptr<Solver> makeSolver(const std::string& name,
                                   const nlohmann::json& params = nlohmann::json::object());

}  // namespace mpc
