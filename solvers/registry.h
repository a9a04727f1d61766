// Name -> factory for every solver, so the harness and benchmarks never
// include a concrete solver.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "solvers/solver.h"

namespace mpc {

std::vector<std::string> solverNames();
// Throws std::invalid_argument listing the valid names, or naming a bad parameter.
std::unique_ptr<Solver> makeSolver(const std::string& name,
                                   const nlohmann::json& params = nlohmann::json::object());

}  // namespace mpc
