#include "solvers/registry.h"

#include <functional>
#include <stdexcept>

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
struct Entry {
  std::string name;
  Factory make;
  std::vector<std::string> roles;  // solverRoles()
};
const std::vector<Entry>& factories() {
  static const std::vector<Entry> table = {
      {"agd", [] { return std::make_unique<AgdSolver>(); }, {}},
      {"agd-al", [] { return std::make_unique<AgdAlSolver>(); }, {"handles_constraints"}},
      {"ddp", [] { return std::make_unique<DdpSolver>(); }, {}},
      {"ddp-al", [] { return std::make_unique<DdpAlSolver>(); },
       {"handles_constraints", "handles_control_bounds"}},
      {"ddp-box", [] { return std::make_unique<DdpBoxSolver>(); }, {"handles_control_bounds"}},
      {"gd", [] { return std::make_unique<GdSolver>(); }, {}},
      {"ipopt", [] { return std::make_unique<IpoptSolver>(); },
       {"reference", "handles_constraints", "handles_control_bounds"}},
      {"nesterov", [] { return std::make_unique<NesterovSolver>(); }, {}},
  };
  return table;
}

const Entry& entry(const std::string& name) {
  for (const Entry& e : factories())
    if (e.name == name) return e;
  std::string valid;
  for (const auto& n : solverNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown solver '" + name + "' (valid: " + valid + ")");
}
}  // namespace

std::vector<std::string> solverNames() {
  std::vector<std::string> names;
  for (const Entry& e : factories()) names.push_back(e.name);
  return names;
}

std::vector<std::string> solverRoles(const std::string& name) { return entry(name).roles; }

std::unique_ptr<Solver> makeSolver(const std::string& name, const nlohmann::json& params) {
  auto solver = entry(name).make();
  solver->setParameters(params);
  return solver;
}

}  // namespace mpc
