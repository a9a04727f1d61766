#include "solvers/registry.h"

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
template <class S>
std::unique_ptr<Solver> make() {
  return std::make_unique<S>();
}
}  // namespace

const Registry<SolverType>& solverTypes() {
  static const Registry<SolverType> table(
      "solver",
      {
          {"agd", {}, make<AgdSolver>},
          {"agd-al", {"handles_constraints"}, make<AgdAlSolver>},
          {"ddp", {}, make<DdpSolver>},
          {"ddp-al", {"handles_constraints", "handles_control_bounds"}, make<DdpAlSolver>},
          {"ddp-box", {"handles_control_bounds"}, make<DdpBoxSolver>},
          {"gd", {}, make<GdSolver>},
          {"ipopt",
           {"reference", "handles_constraints", "handles_control_bounds"},
           make<IpoptSolver>},
          {"nesterov", {}, make<NesterovSolver>},
      });
  return table;
}

std::vector<std::string> solverNames() { return solverTypes().names(); }

std::vector<std::string> solverRoles(const std::string& name) {
  return solverTypes().at(name).roles;
}

std::unique_ptr<Solver> makeSolver(const std::string& name, const nlohmann::json& params) {
  auto solver = solverTypes().at(name).make();
  solver->setParameters(params);
  return solver;
}

}  // namespace mpc
