// Nesterov's accelerated gradient on the single-shooting problem, constant
// step, with O'Donoghue & Candes adaptive restart:
//   u+ = y - alpha grad J(y),  y = u+ + (t-1)/t+ (u+ - u),  t+ = (1 + sqrt(1 + 4 t^2)) / 2,
// restarting (t = 1, y = u+) when J(u+) > J(u) ("function") or when
// grad J(y) . (u+ - u) > 0 ("gradient"); "none" never restarts.
// The gradient is only evaluated at y, so the tolerance is tested there: a
// converged solve returns that y, with its gradient norm. A solve stopped by
// its budget returns u+, the last iterate, and reports the last norm taken
// (at the y that step started from): u+'s own would cost another gradient.
// Warm start: the trajectory's us are the initial guess; the momentum starts
// afresh every solve. Default step as for gd (measured: 2e-3 stable, 3e-3 diverges).
#pragma once

#include "solvers/solver.h"

namespace mpc {

class NesterovSolver : public Solver {
 public:
  enum class Restart { None, Function, Gradient };
  std::string name() const override { return "nesterov"; }
  void setParameters(const nlohmann::json& params) override;
  nlohmann::json parameters() const override;
  std::vector<ParameterPart> parameterDocs() const override;
  const SolveResult& solve(const Ocp& ocp, Trajectory& trajectory, const Budget& budget) override;
  void reset() override {}

 private:
  struct Settings {  // keys, defaults and bounds: nesterov.cpp's table
    double alpha;
    Restart restart;
  };
  static const FieldTable<Settings>& fields();
  Settings s_ = fields().defaults();
  std::vector<Vec> grad_, y_us_, y_xs_, next_us_, next_xs_;
  SolveResult result_;  // solve() returns it
};

}  // namespace mpc
