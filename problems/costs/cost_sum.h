// The OCP's cost as a list of terms (Crocoddyl's cost sum): each a named
// residual under the quadratic activation with a weight per node, evaluated
// in the list's order. A new term is one file pair here and one line in
// cost_sum.cpp's list (and its id below); everything else iterates the list.
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "problems/costs/cost.h"

namespace mpc {

// The authors' weights (configs/paper-setup.md). Their OCP library multiplies
// every terminal weight by dt, hence the derived defaults; the tracking weights
// of the circle (set when it starts) are not. The two phases' tracking weights
// are applied to the nodes by the task (harness/scenario.cpp); a new Ocp starts
// with the tracking phase's.
struct CostWeights {
  double ee_tracking = 30.0;                   // running nodes, from the task's start
  double ee_tracking_terminal = 30.0;          // terminal node, from the task's start
  double ee_reaching = 1.0;                    // running nodes, before the task's start
  std::optional<double> ee_reaching_terminal;  // terminal, before the start; unset: 10 dt
  double state_reg = 0.01;
  std::optional<double> state_reg_terminal;  // unset: state_reg dt
  double torque_reg = 1e-4;
  double ee_orientation = 0;  // running and terminal nodes; 0: off
  Vec state_w;                // s, nx entries; empty: the paper's (20,20,20,10,10,10,10, 2 x7)
  Vec torque_w;               // t, nu entries; empty: ones
};

// The terms in the order they are evaluated and summed; the names are their
// weights' config keys and the metrics' columns.
enum CostTerm : int { kStateReg, kEeTracking, kTorqueReg, kEeOrientation, kCostTermCount };
const char* const kCostTermNames[kCostTermCount] = {"state_reg", "ee_tracking", "torque_reg",
                                                    "ee_orientation"};

// One evaluation's value of every term (0 for a term switched off).
struct CostTerms {
  std::array<double, kCostTermCount> value{};
  double operator[](CostTerm t) const { return value[t]; }
  double total() const;
};

// Which terms a gradient pass takes: the adjoint gradient adds the terms that
// read the site's Jacobians after the provider's vjp (which leaves them), the
// others (the gravity channel among them) before it.
enum class TermSet { All, WithoutSiteJacobians, SiteJacobiansOnly };

class CostSum {
 public:
  // Every weight resolved (resolveDerivedWeights), state_w and torque_w sized;
  // throws std::invalid_argument naming the weight when one is negative or not finite.
  CostSum(const CostWeights& weights, const Vec& x_ref, int nv);

  int size() const { return static_cast<int>(costs_.size()); }
  const Cost& operator[](int i) const { return costs_[i]; }
  // The term's index, -1 when there is none of that name.
  int index(std::string_view name) const;

  std::vector<CostData> createData(bool terminal) const;
  // Whether the terms on (weight > 0) at a node need this of DynamicsData.
  bool needs(const std::vector<CostData>& d, unsigned what) const;

  // sum of w/2 |r|^2 at p, each term's value into terms when given.
  double value(std::vector<CostData>& d, const NodePoint& p, CostTerms* terms) const;
  // out.lx, lu, lg += the terms' gradients times scale (dt for a running node).
  void addGradient(std::vector<CostData>& d, const NodePoint& p, double scale, CostDerivatives& out,
                   TermSet which) const;
  // out.lxx, luu, lux = the terms' Gauss-Newton Hessians times scale, after
  // addGradient(All) at p.
  void gaussNewton(std::vector<CostData>& d, const NodePoint& p, double scale,
                   CostDerivatives& out) const;

 private:
  std::vector<Cost> costs_;
};

}  // namespace mpc
