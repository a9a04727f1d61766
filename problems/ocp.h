// The paper's optimal control problem (configs/paper-setup.md):
// state x = (q, v), joint torques u, semi-implicit Euler at dt over N nodes,
//   J = sum_{k<N} dt l_k(x_k, u_k) + l_N(x_N),
// with each node's cost a sum of terms (problems/costs/cost_sum.h), each a
// residual r under the quadratic activation with a weight per node,
// w_{i,k}/2 |r_i(x_k, u_k)|^2, in the list's order (the paper's list:
// problems/costs/paper_terms.h). The task sets each node's target and weight
// of the terms it drives (the authors switch weights when the circle starts;
// harness/loop/scenario.h) through typed handles (term<EePosition>(),
// termParams); any term can be re-weighted per node (setWeight), and a
// weight of 0 switches a term off at that node.
// Solvers see it through rollout, step, calcDiff and the adjoint gradients,
// which write into the solver's own OcpData (problems/ocp_data.h), and read
// each node's derivatives there (OcpData::node(k)).
// Inequality constraints g(x_k) <= 0 on nodes 1..N ride along as constraints()
// (problems/constraints/): the OCP's cost ignores them; the solvers that
// handle them (agd-al, ddp-al, ipopt) read them, a penalty on them entering
// the gradients as an ObjectiveExtension (problems/objective.h). Control
// bounds are controlBounds() (ddp-box, agd's projection, ipopt).
#pragma once

#include <cstdint>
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
#include "problems/ocp_data.h"

namespace mpc {

struct OcpSettings {
  int horizon = 5;
  double dt_s = 0.04;
  std::vector<Cost> costs;  // the term list; empty: the paper's (paperTerms of CostWeights{})
  Vec x_ref;  // empty: (paper q0, 0)
  ControlBounds control_bounds;  // empty: unbounded controls
  std::vector<ConstraintFamily> constraints;  // the families on; empty: unconstrained
};

// A term of the OCP's list, by its place in it; Term<R> is one whose residual
// is an R, checked when Ocp::term<R>() hands it out, so that termParams gives
// R's per-node parameters (R::Params) without a cast at the call site.
struct TermId {
  int index = -1;
};
template <class R>
struct Term : TermId {};

// The problem's definition: the model, the settings, the term list and the
// constraint families, and what the task sets per node between solves (the
// initial state, each term's weight and parameters). A solve reads it and
// changes nothing in it: every pass writes into an OcpData (problems/
// ocp_data.h) of the caller's, so that any number of solvers share one Ocp,
// each with its own data. Not copyable: a data reads its parameters in place.
class Ocp {
 public:
  // Throws std::invalid_argument naming the setting on a bad horizon, dt, weight size
  // or control bounds (checkControlBounds).
  Ocp(std::shared_ptr<const DynamicsProvider> dynamics, OcpSettings settings);
  Ocp(const Ocp&) = delete;
  Ocp& operator=(const Ocp&) = delete;
  Ocp(Ocp&&) = default;  // the parameters stay where the datas read them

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
  // Node 0..N's parameters of a term (its target, its reference). Throws
  // std::invalid_argument on a bad node.
  template <class R>
  typename R::Params& termParams(Term<R> t, int node) {
    requireNode(node);
    ++revision_;
    return static_cast<typename R::Params&>(*nodes_[node].params[t.index]);
  }
  template <class R>
  const typename R::Params& termParams(Term<R> t, int node) const {
    requireNode(node);
    return static_cast<const typename R::Params&>(*nodes_[node].params[t.index]);
  }
  // A term's weight at node 0..N (finite, >= 0; 0 switches it off there, and
  // what only it reads is not computed there). They start at the list's.
  // Throws std::invalid_argument on a bad node or weight, or a nonzero weight
  // at the terminal node for a term without a terminal part (torque_reg).
  void setWeight(TermId term, int node, double weight);
  double weight(TermId term, int node) const { return nodes_[node].weights[term.index]; }
  const CostSum& costs() const { return costs_; }
  // Unique among the process's OCPs (0 is none's): what a data, or a
  // solver's scratch sized for one OCP, records to tell whose it is.
  std::uint64_t id() const { return id_; }

  // A data for the passes below (problems/ocp_data.h), or the one in slot
  // when this OCP made it: a solver keeps its data there across the solves
  // of one OCP and gets a new one for another.
  std::unique_ptr<OcpData> createData() const;
  OcpData& data(std::unique_ptr<OcpData>& slot) const;

  // The passes: each writes into d (made by this OCP; std::logic_error otherwise).
  //
  // xs[0] = x0, xs[k+1] = f(xs[k], us[k]); returns J. xs must hold N+1 states.
  double rollout(OcpData& d, const std::vector<Vec>& us, std::vector<Vec>& xs) const;
  // Running node k: x_next = f(x, u); returns dt l(x, u).
  double step(OcpData& d, int k, const VecRef& x, const VecRef& u, Vec& x_next) const;
  double terminalCost(OcpData& d, const VecRef& x) const;
  // fx, fu, lx, lu at (xs, us), and with hessians the Gauss-Newton lxx, luu, lux.
  void calcDiff(OcpData& d, const std::vector<Vec>& xs, const std::vector<Vec>& us,
                bool hessians) const;
  // The gradient of J (with an extension, of J + sum_k P_k) over the
  // controls into grad (N vectors of nu entries), two ways:
  //
  // By the adjoint pass over d's last calcDiff at (xs, us), from its fx, fu,
  // lx and lu; throws std::logic_error when this OCP or d changed since then.
  void gradientOverCalcDiff(OcpData& d, std::vector<Vec>& grad, const std::vector<Vec>& xs,
                            ObjectiveExtension* extension = nullptr) const;
  // At (xs, us) by the adjoint pass with the dynamics' vector-Jacobian
  // products: no Jacobian is formed, and a node's dynamics values are reused
  // when d holds them at (xs[k], us[k]), as after rollout(d, us, xs).
  // Returns the gradient's norm. It overwrites the nodes' lx and lu, so a
  // gradientOverCalcDiff needs a new calcDiff after it.
  double gradient(OcpData& d, const std::vector<Vec>& xs, const std::vector<Vec>& us,
                  std::vector<Vec>& grad, ObjectiveExtension* extension = nullptr) const;
  // Node k's cost derivatives alone, from the kinematics and gravity terms
  // d's last calcDiff left in its node k (calcDiff's cost part, for
  // benchmarks); throws std::logic_error when this OCP changed since then.
  void costDerivatives(OcpData& d, int k, const VecRef& x, const VecRef& u, bool hessians) const;

  // The running cost's terms (not scaled by dt) at one state and torque,
  // with the weights and parameters node 0 has (the closed loop scores each
  // cycle by them after its solve).
  TermValues runningTerms(OcpData& d, const VecRef& x, const VecRef& u) const;
  // g(q), the gravity-compensation torque.
  Vec gravity(OcpData& d, const VecRef& q) const;
  // A dynamics cache with the nodes' frames (rotations off), on which the
  // terms' and the families' data evaluate as on a node's (the constraints
  // at the plant's state).
  std::unique_ptr<DynamicsData> createDynamicsData() const;
  // Each family's frames in a createDynamicsData() (ConstraintSet::createData's).
  const std::vector<std::vector<int>>& familyFrames() const { return family_frames_; }

 private:
  // What a node's passes read of the model besides the term list: the
  // terms' weights and parameters, and which frames' rotations it computes
  // (where a term on there reads one).
  struct Node : NodeTerms {
    std::vector<char> rotations;  // per frame
  };
  // Checks that d is this OCP's and brings it up to the model's revision.
  void sync(OcpData& d) const;
  // Reads the frames, gravity (running) and their derivatives from n.dyn.
  void costDerivatives(const Node& m, NodeData& n, const VecRef& x, const VecRef& u,
                       bool terminal, bool hessians) const;
  void requireNode(int node) const;
  // Whether some term's weight at m or a family reads frame f's rotation.
  void updateRotations(Node& m) const;
  void requireCurrentDerivatives(const OcpData& d, const char* what) const;

  std::shared_ptr<const DynamicsProvider> dynamics_;
  OcpSettings settings_;
  int nv_;
  CostSum costs_;
  ConstraintSet constraints_;
  // The frames every node's dynamics computes, registered in this order:
  // createDynamicsData's, and where each term's and family's sites are in them.
  std::unique_ptr<DynamicsData> frames_;
  std::vector<std::vector<int>> term_frames_, family_frames_;
  Vec x0_;
  std::vector<Node> nodes_;  // N running nodes and the terminal node
  std::uint64_t id_;
  // The version of what the setters change: a data syncs to it, a calcDiff records it.
  std::uint64_t revision_ = 0;

  friend class OcpData;
};

}  // namespace mpc
