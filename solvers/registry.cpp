#include "solvers/registry.h"

#include <functional>
#include <stdexcept>
#include <utility>

#include "solvers/agd.h"
#include "solvers/agd_al.h"
#include "solvers/ddp.h"
#include "solvers/ddp_al.h"
#include "solvers/ddp_box.h"
#include "solvers/gd.h"
#include "solvers/ipopt.h"
#include "solvers/nesterov.h"

namespace mpc {

namespace {
using Factory = std::function<std::unique_ptr<Solver>()>;
const std::vector<std::pair<std::string, Factory>>& factories() {
  static const std::vector<std::pair<std::string, Factory>> table = {
      {"agd", [] { return std::make_unique<AgdSolver>(); }},
      {"agd-al", [] { return std::make_unique<AgdAlSolver>(); }},
      {"ddp", [] { return std::make_unique<DdpSolver>(); }},
      {"ddp-al", [] { return std::make_unique<DdpAlSolver>(); }},
      {"ddp-box", [] { return std::make_unique<DdpBoxSolver>(); }},
      {"gd", [] { return std::make_unique<GdSolver>(); }},
      {"ipopt", [] { return std::make_unique<IpoptSolver>(); }},
      {"nesterov", [] { return std::make_unique<NesterovSolver>(); }},
  };
  return table;
}
}  // namespace

std::vector<std::string> solverNames() {
  std::vector<std::string> names;
  for (const auto& f : factories()) names.push_back(f.first);
  return names;
}

std::unique_ptr<Solver> makeSolver(const std::string& name, const nlohmann::json& params) {
  for (const auto& f : factories()) {
    if (f.first != name) continue;
    auto solver = f.second();
    solver->setParameters(params);
    return solver;
  }
  std::string valid;
  for (const auto& n : solverNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown solver '" + name + "' (valid: " + valid + ")");
}

}  // namespace mpc
