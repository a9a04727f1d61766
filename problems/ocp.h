// The paper's optimal control problem (../shared/reference/paper-setup.md):
// state x = (q, v), joint torques u, semi-implicit Euler at dt over N nodes,
//   J = sum_{k<N} dt l(x_k, u_k) + l_N(x_N),
//   l   = w_ee/2 |p_ee(q) - p_k|^2 + w_x/2 |s .* (x - x_ref)|^2 + w_u/2 |t .* (u - g(q))|^2,
//   l_N = w_ee/2 |p_ee(q) - p_N|^2 + w_x/2 |s .* (x - x_ref)|^2,
// where the tracking term of node k is switched off while the task is idle.
// Solvers see it through rollout, step, calcDiff and the adjoint gradients.
#pragma once

#include <memory>
#include <vector>

#include "problems/dynamics.h"

namespace mpc {

struct CostWeights {
  double ee_tracking = 30.0;
  double state_reg = 0.01;
  double torque_reg = 1e-4;
  double ee_tracking_terminal = 30.0;
  double state_reg_terminal = 0.01;
  Vec state_w;   // s, nx entries; empty: the paper's (20,20,20,10,10,10,10, 2 x7)
  Vec torque_w;  // t, nu entries; empty: ones
};

struct OcpSettings {
  int horizon = 5;
  double dt_s = 0.04;
  CostWeights weights;
  Vec x_ref;  // empty: (paper q0, 0)
};

// The paper's q0 (rad), the configuration the arm starts in and regularises to.
Vec paperInitialConfiguration();
// The paper's state-regularisation weights s for the 7-dof arm (q, then v).
Vec paperStateWeights();

struct CostTerms {
  double ee_tracking = 0, state_reg = 0, torque_reg = 0;
  double total() const { return ee_tracking + state_reg + torque_reg; }
};

// One node's derivatives (running nodes use all; the terminal node lx, lxx).
struct NodeData {
  NodeData(std::unique_ptr<DynamicsData> dynamics, int nx, int nu);
  std::unique_ptr<DynamicsData> dyn;  // fx, fu live here
  Vec lx, lu;
  Mat lxx, luu, lux;  // Gauss-Newton; lux is nu x nx
  Mat weighted_gravity_dq;  // scratch: t^2 .* dg/dq
  Vec state_residual, torque_residual;  // scratch
};

class Ocp {
 public:
  // Throws std::invalid_argument naming the setting on a bad horizon, dt or weight size.
  Ocp(std::shared_ptr<const DynamicsProvider> dynamics, OcpSettings settings);

  int horizon() const { return settings_.horizon; }
  int nx() const { return 2 * nv_; }
  int nu() const { return nv_; }
  double dt() const { return settings_.dt_s; }
  const DynamicsProvider& dynamics() const { return *dynamics_; }

  // Throws std::invalid_argument on a wrong size or a non-finite entry.
  void setInitialState(const VecRef& x0);
  const Vec& initialState() const { return x0_; }
  // Node 0..N; an inactive node has no tracking term.
  void setTarget(int node, const Eigen::Vector3d& p, bool active = true);

  // xs[0] = x0, xs[k+1] = f(xs[k], us[k]); returns J. xs must hold N+1 states.
  double rollout(const std::vector<Vec>& us, std::vector<Vec>& xs);
  // Running node k: x_next = f(x, u); returns dt l(x, u).
  double step(int k, const VecRef& x, const VecRef& u, Vec& x_next);
  double terminalCost(const VecRef& x);
  // fx, fu, lx, lu at (xs, us), and with hessians the Gauss-Newton lxx, luu, lux.
  void calcDiff(const std::vector<Vec>& xs, const std::vector<Vec>& us, bool hessians);
  // dJ/du_k by the adjoint pass over the last calcDiff; throws std::logic_error
  // when the problem changed since then.
  void gradient(std::vector<Vec>& grad);
  // dJ/du_k at (xs, us) into grad (N vectors of nu entries), by the adjoint
  // pass with the dynamics' vector-Jacobian products: no Jacobian is formed,
  // and a node's dynamics values are reused when its data holds them at
  // (xs[k], us[k]), as after rollout(us, xs). Returns |dJ/dU|. It leaves in
  // the nodes lu and an lx without the -dg/dq^T lu term, so gradient(grad)
  // needs a new calcDiff after it.
  double gradient(const std::vector<Vec>& xs, const std::vector<Vec>& us, std::vector<Vec>& grad);
  const NodeData& node(int k) const { return nodes_[k]; }
  // Node k's cost derivatives alone, from the kinematics and gravity terms the
  // last calcDiff left in node(k).dyn (calcDiff's cost part, for benchmarks);
  // throws std::logic_error when the problem changed since then.
  void costDerivatives(int k, const VecRef& x, const VecRef& u, bool hessians);

  // The running cost's terms (not scaled by dt) at one state and torque.
  CostTerms runningTerms(const VecRef& x, const VecRef& u, const Eigen::Vector3d& target,
                         bool active);
  // g(q), the gravity-compensation torque.
  Vec gravity(const VecRef& q);

 private:
  // Both read ee_pos, gravity (running) and their derivatives from n.dyn.
  CostTerms terms(NodeData& n, const VecRef& x, const VecRef& u, const Eigen::Vector3d& target,
                  bool active, bool terminal) const;
  void costDerivatives(NodeData& n, const VecRef& x, const VecRef& u, int k, bool terminal,
                       bool hessians) const;
  // The two parts of the cost gradient that both gradients share: lx from the
  // tracking (ee_pos, ee_jac) and state terms; lu of the torque term (from
  // gravity), whose q-derivative -dg/dq^T lu each adds its own way.
  void stateGradient(NodeData& n, const VecRef& x, int k, bool terminal) const;
  void torqueGradient(NodeData& n, const VecRef& u) const;

  std::shared_ptr<const DynamicsProvider> dynamics_;
  OcpSettings settings_;
  int nv_;
  Vec x0_;
  std::vector<Eigen::Vector3d> targets_;
  std::vector<char> active_;
  std::vector<NodeData> nodes_;  // N running nodes and the terminal node
  NodeData scratch_;             // for runningTerms and gravity
  Vec lambda_, lambda_next_;     // adjoint
  bool derivatives_current_ = false;
};

}  // namespace mpc
