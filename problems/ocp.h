// The paper's optimal control problem (configs/paper-setup.md):
// state x = (q, v), joint torques u, semi-implicit Euler at dt over N nodes,
//   J = sum_{k<N} dt l_k(x_k, u_k) + l_N(x_N),
//   l_k = w_k/2 |p_ee(q) - p_k|^2 + w_x/2 |s .* (x - x_ref)|^2 + w_u/2 |t .* (u - g(q))|^2,
//   l_N = w_N/2 |p_ee(q) - p_N|^2 + w_xN/2 |s .* (x - x_ref)|^2,
// where each node's tracking weight w_k and target p_k are set by the task
// (the authors switch weights when the circle starts; harness/scenario.h).
// Solvers see it through rollout, step, calcDiff and the adjoint gradients.
// Inequality constraints g(x_k) <= 0 on nodes 1..N ride along as constraints()
// (problems/constraints/): the OCP's cost ignores them; the solvers that
// handle them (agd-al, ipopt) read them, with the adjoint gradient's hook for
// a penalty's gradient.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "problems/constraints/constraint_set.h"
#include "problems/dynamics.h"

namespace mpc {

// The authors' weights (configs/paper-setup.md). Their OCP library multiplies
// every terminal weight by dt, hence the derived defaults; the tracking weights
// of the circle (set when it starts) are not. The two phases' tracking weights
// are applied to the nodes by the task (harness/scenario.cpp); a new Ocp starts
// with the tracking phase's.
struct CostWeights {
  double ee_tracking = 30.0;           // running nodes, from the task's start
  double ee_tracking_terminal = 30.0;  // terminal node, from the task's start
  double ee_reaching = 1.0;            // running nodes, before the task's start
  std::optional<double> ee_reaching_terminal;  // terminal, before the start; unset: 10 dt
  double state_reg = 0.01;
  std::optional<double> state_reg_terminal;    // unset: state_reg dt
  double torque_reg = 1e-4;
  Vec state_w;   // s, nx entries; empty: the paper's (20,20,20,10,10,10,10, 2 x7)
  Vec torque_w;  // t, nu entries; empty: ones
};

struct OcpSettings {
  int horizon = 5;
  double dt_s = 0.04;
  CostWeights weights;
  Vec x_ref;  // empty: (paper q0, 0)
  ConstraintSettings constraints;  // every family off by default
};

// Fills the terminal weights left unset with their dt-scaled defaults; throws
// std::invalid_argument naming the setting when dt is not positive.
void resolveDerivedWeights(OcpSettings& settings);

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

// What a solver adds to the states' cost gradients lx of nodes 1..N before
// the adjoint pass propagates them (an augmented Lagrangian's penalty, whose
// gradient is (dg/dx)^T w). d holds ee_pos and ee_jac at x's q.
class StateGradientHook {
 public:
  virtual void addStateGradient(int k, const DynamicsData& d, const VecRef& x, Vec& lx) const = 0;

 protected:
  ~StateGradientHook() = default;
};

class Ocp {
 public:
  // Throws std::invalid_argument naming the setting on a bad horizon, dt or weight size.
  Ocp(std::shared_ptr<const DynamicsProvider> dynamics, OcpSettings settings);

  int horizon() const { return settings_.horizon; }
  int nx() const { return 2 * nv_; }
  int nu() const { return nv_; }
  double dt() const { return settings_.dt_s; }
  // Every weight resolved (resolveDerivedWeights).
  const OcpSettings& settings() const { return settings_; }
  const DynamicsProvider& dynamics() const { return *dynamics_; }
  // g(x_k) <= 0 on nodes 1..N, built from settings().constraints.
  const ConstraintSet& constraints() const { return constraints_; }

  // Throws std::invalid_argument on a wrong size or a non-finite entry.
  void setInitialState(const VecRef& x0);
  const Vec& initialState() const { return x0_; }
  // Node 0..N: the tracking term's target and weight (0 switches it off; a
  // running node's cost is multiplied by dt on top). Weights start at the
  // tracking phase's (ee_tracking, ee_tracking_terminal).
  void setTarget(int node, const Eigen::Vector3d& p);
  void setTrackingWeight(int node, double weight);
  const Eigen::Vector3d& target(int node) const { return targets_[node]; }
  double trackingWeight(int node) const { return tracking_w_[node]; }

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
  // needs a new calcDiff after it. With a hook, the gradient is that of J
  // plus whatever the hook adds to the nodes' lx.
  double gradient(const std::vector<Vec>& xs, const std::vector<Vec>& us, std::vector<Vec>& grad,
                  const StateGradientHook* hook = nullptr);
  const NodeData& node(int k) const { return nodes_[k]; }
  // Node k's cost derivatives alone, from the kinematics and gravity terms the
  // last calcDiff left in node(k).dyn (calcDiff's cost part, for benchmarks);
  // throws std::logic_error when the problem changed since then.
  void costDerivatives(int k, const VecRef& x, const VecRef& u, bool hessians);

  // The running cost's terms (not scaled by dt) at one state and torque, with
  // the tracking term at the given target and weight.
  CostTerms runningTerms(const VecRef& x, const VecRef& u, const Eigen::Vector3d& target,
                         double tracking_weight);
  // g(q), the gravity-compensation torque.
  Vec gravity(const VecRef& q);

 private:
  // Both read ee_pos, gravity (running) and their derivatives from n.dyn.
  CostTerms terms(NodeData& n, const VecRef& x, const VecRef& u, const Eigen::Vector3d& target,
                  double tracking_weight, bool terminal) const;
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
  ConstraintSet constraints_;
  Vec x0_;
  std::vector<Eigen::Vector3d> targets_;
  std::vector<double> tracking_w_;
  std::vector<NodeData> nodes_;  // N running nodes and the terminal node
  NodeData scratch_;             // for runningTerms and gravity
  Vec lambda_, lambda_next_;     // adjoint
  bool derivatives_current_ = false;
};

}  // namespace mpc
