// Whatever a solver adds to the OCP's objective beyond its cost terms, as a
// function of the states x_1..x_N of the controls' rollout:
//   L(U) = J(U) + sum_{k=1..N} P_k(x_k)
// (an augmented Lagrangian's penalty on the constraints, solvers/
// augmented_lagrangian.h). One interface for every solver that takes one:
// the OCP's adjoint gradients add its state gradients, a Gauss-Newton solver
// (ddp) its Hessian blocks and its line search's trial values, and a solve
// marks its iterates and iterations.
#pragma once

#include <vector>

#include "problems/dynamics.h"

namespace mpc {

class OcpData;

class ObjectiveExtension {
 public:
  // Makes the rolled-out states xs the iterate (data's nodes as the rollout
  // into it left them) and returns sum_k P_k there.
  virtual double evaluate(const OcpData& data, const std::vector<Vec>& xs) = 0;
  // lx += dP_k/dx at the iterate's x_k (k = 1..N; d holds its frames' pos and
  // jac at x's q).
  virtual void addStateGradient(int k, const DynamicsData& d, const VecRef& x, Vec& lx) = 0;
  // lx as addStateGradient and lxx += P_k's Gauss-Newton Hessian there.
  virtual void addGaussNewton(int k, const DynamicsData& d, const VecRef& x, Vec& lx,
                              Mat& lxx) = 0;
  // P_k at a trial state (a line search's), leaving the iterate as it is;
  // d holds its frames' pos at x's q.
  virtual double trialValue(int k, const DynamicsData& d, const VecRef& x) = 0;
  // After iteration `iteration` (0-based within the solve) of the iterate
  // last evaluated; returns sum_k P_k at that iterate as it is now (an
  // extension may change itself between iterations, as multipliers do).
  virtual double iterationDone(int iteration) = 0;

 protected:
  ~ObjectiveExtension() = default;
};

}  // namespace mpc
