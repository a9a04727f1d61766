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
  const SolveResult& solve(Ocp& ocp, Trajectory& trajectory, const Budget& budget) override;
  void reset() override {}

 private:
  struct Settings {
    double alpha = 2e-3, armijo_c = 1e-4;
    bool armijo = false;
    int max_backtracks = 30;
  };
  Settings s_;
  std::vector<Vec> grad_, trial_us_, trial_xs_;
  SolveResult result_;  // solve() returns it
};

}  // namespace mpc
