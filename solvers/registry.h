// Name -> factory for every solver, so the harness and benchmarks never
// include a concrete solver.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "problems/registry.h"
#include "solvers/solver.h"

namespace mpc {

// One line of solvers/registry.cpp's table.
struct SolverType {
  const char* name;
  // What the solver is for: "reference" (solved to convergence, the others'
  // yardstick), "handles_constraints" (the constraints.* families),
  // "handles_control_bounds" (constraints.torque). mpcbench list --json and
  // the result files carry them, so no script keeps a list of names.
  std::vector<std::string> roles;
  std::unique_ptr<Solver> (*make)();
};

const Registry<SolverType>& solverTypes();

// solverTypes().names().
std::vector<std::string> solverNames();
// solverTypes().at(name).roles: throws std::invalid_argument for an unknown solver.
std::vector<std::string> solverRoles(const std::string& name);
// Throws std::invalid_argument listing the valid names, or naming a bad parameter.
std::unique_ptr<Solver> makeSolver(const std::string& name,
                                   const nlohmann::json& params = nlohmann::json::object());

}  // namespace mpc
