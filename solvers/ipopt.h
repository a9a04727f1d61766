// Ipopt 3.11 (interior point, MUMPS) on the OCP as a multiple-shooting NLP:
// the reference a general-purpose NLP solver gives for the specialised ones.
//
//   variables   w = (u_0, x_1, u_1, x_2, ..., u_{N-1}, x_N); x_0 is the OCP's
//               initial state, a constant, not a variable tied by a constraint
//   constraints x_{k+1} - f(x_k, u_k) = 0,  k = 0..N-1, then
//               g(x_k) <= 0, k = 1..N: the OCP's path constraints
//               (problems/constraints/constraint_set.h)
//   objective   J = sum_k dt l(x_k, u_k) + l_N(x_N)   (ocp.step, ocp.terminalCost)
//   bounds      lower <= u_k <= upper, the OCP's controlBounds() when it has them
//
// Gradients and constraint Jacobians are the OCP's exact first derivatives;
// the Jacobian's sparsity is the identity and dense f_x, f_u and dg/dx blocks
// only.
//
// Hessian ("hessian"): "gauss-newton" (default) passes the OCP's
// Gauss-Newton lxx, luu, lux and no constraint curvature (neither the
// dynamics' nor the path constraints', e.g. a half-space's through p_ee(q));
// "limited-memory" is Ipopt's L-BFGS on the Lagrangian. Gauss-Newton is not the Lagrangian's
// Hessian (it drops the curvature of the end-effector residual and of the
// dynamics, weighted by the tracking error and the costates), so its local
// rate is only linear; but the dropped terms are small here: on the paper OCP
// with targets from t = 2.5 s (tests/ipopt_test.cpp) the KKT error falls ~10x
// per iteration, to 1e-8 in 9 iterations. L-BFGS (6 pairs) on its 105
// variables reaches 1e-6 after 416 iterations there and then stalls (asked
// for 1e-8 it fails at 2.3e-6 after 932); with targets from t = 2 s it needs
// 354 iterations for 1e-6 and 723 for 1e-8.
//
// Budget: iterations -> max_iter; tolerance -> tol (Ipopt's scaled KKT
// error); the wall clock is checked after every iteration by the shared rule
// (stop when the slowest iteration so far would overrun it). The trace's
// grad_norm is max(inf_pr, inf_du) and its cost Ipopt's objective, both at
// Ipopt's (possibly infeasible) iterate. Ipopt's set-up before its first
// iteration (~1.5 ms at N = 5) counts towards the first iteration's time.
//
// Warm start: the trajectory's us, with xs re-rolled out from x0, are Ipopt's
// starting point; its multipliers start afresh. On return us are Ipopt's last
// iterate's controls, xs their rollout from x0 and result.cost its cost.
// Outcomes: Converged when Ipopt met tol; MaxIterations; WallClock; Diverged
// when Ipopt's iterates diverged or turned non-finite, or its controls do not
// roll out finitely: the warm start is then returned unchanged; Failed for
// any other exit (a stall, a failed restoration), with Ipopt's last iterate.
#pragma once

#include <memory>

#include "solvers/solver.h"

namespace mpc {

class IpoptSolver : public Solver {
 public:
  IpoptSolver();
  ~IpoptSolver() override;

  std::string name() const override { return "ipopt"; }
  void setParameters(const nlohmann::json& params) override;
  nlohmann::json parameters() const override;
  std::vector<ParameterPart> parameterDocs() const override;
  const SolveResult& solve(const Ocp& ocp, Trajectory& trajectory, const Budget& budget) override;
  // Nothing carries over: each solve starts Ipopt's multipliers afresh.
  void reset() override {}
  // The control bounds' multipliers z_L - z_U of the last solve's returned
  // solution (N vectors of nu, zero without bounds; empty when the solve
  // returned its warm start): at a converged bounded optimum
  // dJ/du_k = z_L - z_U, with z_L (u - lower) = z_U (upper - u) = 0.
  const std::vector<Vec>& boundMultipliers() const { return bound_multipliers_; }

 private:
  // Ipopt's application object, kept across solves because creating one
  // (registering every option) costs ~150 us, as much as a DDP solve.
  struct Application;

  struct Settings {  // keys, defaults and bounds: ipopt.cpp's table
    bool gauss_newton;  // else limited-memory
    int verbosity;
  };
  static const FieldTable<Settings>& fields();
  Settings s_ = fields().defaults();
  std::vector<Vec> bound_multipliers_;
  std::unique_ptr<Application> app_;  // null until the first solve after setParameters
  SolveResult result_;  // solve() returns it
};

}  // namespace mpc
