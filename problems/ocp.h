// The paper's optimal control problem (configs/paper-setup.md):
// state x = (q, v), joint torques u, semi-implicit Euler at dt over N nodes,
//   J = sum_{k<N} dt l_k(x_k, u_k) + l_N(x_N),
// with each node's cost a sum of terms (problems/costs/cost_sum.h), each a
// residual r under the quadratic activation with a weight per node,
// w_{i,k}/2 |r_i(x_k, u_k)|^2, in the list's order (the paper's list:
// problems/costs/paper_terms.h). The task sets each node's target and weight
// of the terms it drives (the authors switch weights when the circle starts;
// harness/loop/scenario.h) through typed handles (term<EePosition>()); any term
// can be re-weighted per node (setWeight), and a weight of 0 switches a term
// off at that node.
// Solvers see it through rollout, step, calcDiff and the adjoint gradients,
// and read each node's derivatives in node(k).
// Inequality constraints g(x_k) <= 0 on nodes 1..N ride along as constraints()
// (problems/constraints/): the OCP's cost ignores them; the solvers that
// handle them (agd-al, ddp-al, ipopt) read them, a penalty on them entering
// the gradients as an ObjectiveExtension (problems/objective.h). Control
// bounds are controlBounds() (ddp-box, agd's projection, ipopt).
#pragma once

#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "problems/constraints/constraint_set.h"
#include "problems/control_bounds.h"
#include "problems/costs/cost_sum.h"
#include "problems/costs/paper_terms.h"
#include "problems/dynamics.h"
#include "problems/objective.h"

namespace mpc {

struct OcpSettings {
  int horizon = 5;
  double dt_s = 0.04;
  std::vector<Cost> costs;  // the term list; empty: the paper's (paperTerms of CostWeights{})
  Vec x_ref;  // empty: (paper q0, 0)
  ControlBounds control_bounds;  // empty: unbounded controls
  std::vector<ConstraintFamily> constraints;  // the families on; empty: unconstrained
};

// One node: its dynamics cache, its terms' weights and data, and the cost's
// derivatives (running nodes use all; the terminal node lx, lxx).
struct NodeData : CostDerivatives {
  NodeData(std::unique_ptr<DynamicsData> dynamics, std::vector<CostData> terms, int nx, int nu);
  std::unique_ptr<DynamicsData> dyn;  // fx, fu live here
  std::vector<CostData> costs;        // in the term list's order
};

// A term of the OCP's list, by its place in it; Term<R> is one whose residual
// is an R, checked when Ocp::term<R>() hands it out, so that termData gives
// R's per-node data (R::Data) without a cast at the call site.
struct TermId {
  int index = -1;
};
template <class R>
struct Term : TermId {};


class Ocp {
 public:
  // Throws std::invalid_argument naming the setting on a bad horizon, dt, weight size
  // or control bounds (checkControlBounds).
  Ocp(std::shared_ptr<const DynamicsProvider> dynamics, OcpSettings settings);

  int horizon() const { return settings_.horizon; }
  int nx() const { return 2 * nv_; }
  int nu() const { return nv_; }
  double dt() const { return settings_.dt_s; }
  // x_ref and the term list resolved (the paper's when the settings gave none).
  const OcpSettings& settings() const { return settings_; }
  const DynamicsProvider& dynamics() const { return *dynamics_; }
  // lower <= u_k <= upper on every running node, or empty (enabled() false).
  const ControlBounds& controlBounds() const { return settings_.control_bounds; }
  // g(x_k) <= 0 on nodes 1..N, built from settings().constraints.
  const ConstraintSet& constraints() const { return constraints_; }

  // Throws std::invalid_argument on a wrong size or a non-finite entry.
  void setInitialState(const VecRef& x0);
  const Vec& initialState() const { return x0_; }

  // The list's first term whose residual is an R (the task drives the first
  // ee_position term), or the term of that name; nullopt when there is none.
  template <class R>
  std::optional<Term<R>> term() const {
    for (int i = 0; i < costs_.size(); ++i)
      if (dynamic_cast<const R*>(&costs_[i].residual())) return Term<R>{{i}};
    return std::nullopt;
  }
  std::optional<TermId> term(std::string_view name) const;
  template <class R>
  const R& residual(Term<R> t) const {
    return static_cast<const R&>(costs_[t.index].residual());
  }
  // Node 0..N's data of a term (its target, its reference); the writable
  // one invalidates the derivatives. Throws std::invalid_argument on a bad node.
  template <class R>
  typename R::Data& termData(Term<R> t, int node) {
    requireNode(node);
    derivatives_current_ = false;
    return static_cast<typename R::Data&>(*nodes_[node].costs[t.index].residual);
  }
  template <class R>
  const typename R::Data& termData(Term<R> t, int node) const {
    requireNode(node);
    return static_cast<const typename R::Data&>(*nodes_[node].costs[t.index].residual);
  }
  // A term's weight at node 0..N (finite, >= 0; 0 switches it off there, and
  // what only it reads is not computed there). They start at the list's.
  // Throws std::invalid_argument on a bad node or weight, or a nonzero weight
  // at the terminal node for a term without a terminal part (torque_reg).
  void setWeight(TermId term, int node, double weight);
  double weight(TermId term, int node) const { return nodes_[node].costs[term.index].weight; }
  const CostSum& costs() const { return costs_; }

  // xs[0] = x0, xs[k+1] = f(xs[k], us[k]); returns J. xs must hold N+1 states.
  double rollout(const std::vector<Vec>& us, std::vector<Vec>& xs);
  // Running node k: x_next = f(x, u); returns dt l(x, u).
  double step(int k, const VecRef& x, const VecRef& u, Vec& x_next);
  double terminalCost(const VecRef& x);
  // fx, fu, lx, lu at (xs, us), and with hessians the Gauss-Newton lxx, luu, lux.
  void calcDiff(const std::vector<Vec>& xs, const std::vector<Vec>& us, bool hessians);
  // The gradient of J (with an extension, of J + sum_k P_k) over the
  // controls into grad (N vectors of nu entries), two ways:
  //
  // By the adjoint pass over the last calcDiff at (xs, us), from its fx, fu,
  // lx and lu; throws std::logic_error when the problem changed since then.
  void gradientOverCalcDiff(std::vector<Vec>& grad, const std::vector<Vec>& xs,
                            const ObjectiveExtension* extension = nullptr);
  // At (xs, us) by the adjoint pass with the dynamics' vector-Jacobian
  // products: no Jacobian is formed, and a node's dynamics values are reused
  // when its data holds them at (xs[k], us[k]), as after rollout(us, xs).
  // Returns the gradient's norm. It overwrites the nodes' lx and lu, so a
  // gradientOverCalcDiff needs a new calcDiff after it.
  double gradient(const std::vector<Vec>& xs, const std::vector<Vec>& us, std::vector<Vec>& grad,
                  const ObjectiveExtension* extension = nullptr);
  const NodeData& node(int k) const { return nodes_[k]; }
  // Node k's cost derivatives alone, from the kinematics and gravity terms the
  // last calcDiff left in node(k).dyn (calcDiff's cost part, for benchmarks);
  // throws std::logic_error when the problem changed since then.
  void costDerivatives(int k, const VecRef& x, const VecRef& u, bool hessians);

  // The running cost's terms (not scaled by dt) at one state and torque,
  // with the weights and targets node 0 has (the closed loop scores each cycle
  // by them after its solve).
  TermValues runningTerms(const VecRef& x, const VecRef& u);
  // g(q), the gravity-compensation torque.
  Vec gravity(const VecRef& q);
  // A dynamics cache with the nodes' frames (rotations off), on which the
  // terms' and the families' data evaluate as on a node's (the constraints
  // at the plant's state).
  std::unique_ptr<DynamicsData> createData() const;

 private:
  // Reads the frames, gravity (running) and their derivatives from n.dyn.
  void costDerivatives(NodeData& n, const VecRef& x, const VecRef& u, bool terminal,
                       bool hessians) const;
  void requireNode(int node) const;
  // The node's dynamics compute a frame's rotation iff a term on there reads it.
  void updateRotations(NodeData& n) const;

  std::shared_ptr<const DynamicsProvider> dynamics_;
  OcpSettings settings_;
  int nv_;
  CostSum costs_;
  ConstraintSet constraints_;
  Vec x0_;
  std::vector<NodeData> nodes_;  // N running nodes and the terminal node
  std::unique_ptr<DynamicsData> scratch_;  // for runningTerms and gravity
  Vec lambda_, lambda_next_;     // adjoint
  bool derivatives_current_ = false;
};

}  // namespace mpc
