// The authors' OCP as a term list (configs/paper-setup.md): the shorthand
// `ocp.weights` of the configs, which reads as the list
//   state_reg       r = s .* (x - x_ref)                (running w_x, terminal w_xN)
//   ee_tracking     r = p_ee(q) - p_k                   (w_k and p_k set by the task)
//   torque_reg      r = t .* (u - g(q))                 (running nodes only)
//   ee_orientation  r = log(R_k^T R_ee(q)), in so(3)    (only when its weight is > 0)
// in this order (the order they are evaluated and summed in).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "problems/costs/cost.h"

namespace mpc {

// The authors' weights. Their OCP library multiplies every terminal weight by
// dt, hence the derived defaults; the tracking weights of the circle (set when
// it starts) are not. The two phases' tracking weights are applied to the
// nodes by the task (harness/loop/scenario.cpp).
struct CostWeights {
  double ee_tracking = 30.0;                   // running nodes, from the task's start
  double ee_tracking_terminal = 30.0;          // terminal node, from the task's start
  double ee_reaching = 1.0;                    // running nodes, before the task's start
  std::optional<double> ee_reaching_terminal;  // terminal, before the start; unset: 10 dt
  double state_reg = 0.01;
  std::optional<double> state_reg_terminal;  // unset: state_reg dt
  double torque_reg = 1e-4;
  double ee_orientation = 0;  // running and terminal nodes; 0: no orientation term
  Vec state_w;                // s, nx entries; empty: the paper's (20,20,20,10,10,10,10, 2 x7)
  Vec torque_w;               // t, nu entries; empty: ones
  // The orientation term's reference (world from site); unset: the site's
  // orientation at x_ref's configuration.
  std::optional<Eigen::Quaterniond> ee_orientation_ref;
};

// The list above; throws std::invalid_argument naming the weight when one is
// negative or not finite, or a vector has the wrong size.
std::vector<Cost> paperTerms(const CostWeights& weights, const TermContext& context);

// The paper's q0 (rad), the configuration the arm starts in and regularises to.
Vec paperInitialConfiguration();
// The paper's state-regularisation weights s for the 7-dof arm (q, then v).
Vec paperStateWeights();

}  // namespace mpc
