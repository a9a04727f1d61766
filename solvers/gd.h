// Plain gradient descent on the same single-shooting gradient as AGD:
// u -= alpha g with a constant step, or with Armijo backtracking from alpha
// (accept the first alpha 2^-i with J(u - a g) <= J(u) - c a |g|^2).
// Warm start: the trajectory's us are the initial guess; nothing else carries over.
// The default step is the largest stable one on the paper OCP with a margin
// (measured: 3e-3 converges, 5e-3 diverges; the wrist's small inertia sets it).
#pragma once

#include "solvers/solver.h"

namespace mpc {

class GdSolver : public Solver {
 public:
  std::string name() const override { return "gd"; }
  void setParameters(const nlohmann::json& params) override;
  nlohmann::json parameters() const override;
  std::vector<ParameterPart> parameterDocs() const override;
  const SolveResult& solve(const Ocp& ocp, Trajectory& trajectory, const Budget& budget) override;
  void reset() override {}

 private:
  struct Settings {  // keys, defaults and bounds: gd.cpp's table
    double alpha, armijo_c;
    bool armijo;
    int max_backtracks;
  };
  static const FieldTable<Settings>& fields();
  Settings s_ = fields().defaults();
  std::vector<Vec> grad_, trial_us_, trial_xs_;
  SolveResult result_;  // solve() returns it
};

}  // namespace mpc
