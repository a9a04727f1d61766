// The OCP's cost as a list of terms (Crocoddyl's cost sum): each a named
// residual under the quadratic activation with a weight per node, evaluated
// in the list's order. The list is the config's (ocp.costs, or the paper's
// shorthand ocp.weights: problems/costs/paper_terms.h); the term types are
// problems/costs/terms.h's registry.
#pragma once

#include <array>
#include <memory>
#include <string_view>
#include <vector>

#include "problems/costs/cost.h"

namespace mpc {

// At most this many terms per OCP: a cycle's values fit a fixed array, so
// that recording them allocates nothing.
inline constexpr int kMaxCostTerms = 16;

// One evaluation's value of every term, in the list's order (0 for a term
// switched off at the node).
struct TermValues {
  std::array<double, kMaxCostTerms> value{};
  int size = 0;
  double operator[](int i) const { return value[i]; }
  double total() const;
};

// One node's terms in the OCP's model, in the list's order: each term's
// weight there (0 switches it off there) and its residual's parameters (null
// for a residual without).
struct NodeTerms {
  std::vector<double> weights;
  std::vector<std::unique_ptr<ResidualParams>> params;
};
// One node's residual data of the terms, in a solver's data (OcpData), each
// reading its parameters in the model's NodeTerms of that node.
using TermData = std::vector<std::unique_ptr<ResidualData>>;

// Which terms a gradient pass takes: the adjoint gradient adds the terms that
// read frames' Jacobians after the provider's vjp (which leaves them), the
// others (the gravity channel among them) before it.
enum class TermSet { All, WithoutSiteJacobians, SiteJacobiansOnly };

class CostSum {
 public:
  // Throws std::invalid_argument on a name used twice or more than
  // kMaxCostTerms terms (checkTermList).
  explicit CostSum(std::vector<Cost> terms);

  int size() const { return static_cast<int>(costs_.size()); }
  const Cost& operator[](int i) const { return costs_[i]; }
  // The term's index, -1 when there is none of that name.
  int index(std::string_view name) const;

  // A node's terms with the list's weights and the residuals' first parameters.
  NodeTerms createTerms(bool terminal) const;
  // The data evaluating node's terms; frames[i]: term i's frames in the
  // node's DynamicsData (Residual::addFrames). node must outlive it.
  TermData createData(const NodeTerms& node, const std::vector<std::vector<int>>& frames) const;

  // sum of w/2 |r|^2 at p, each term's value into terms when given.
  double value(const NodeTerms& node, TermData& d, const NodePoint& p, TermValues* terms) const;
  // out.lx, lu, lg += the terms' gradients times scale (dt for a running node).
  void addGradient(const NodeTerms& node, TermData& d, const NodePoint& p, double scale,
                   CostDerivatives& out, TermSet which) const;
  // out.lxx, luu, lux = the terms' Gauss-Newton Hessians times scale, after
  // addGradient(All) at p.
  void gaussNewton(const NodeTerms& node, TermData& d, const NodePoint& p, double scale,
                   CostDerivatives& out) const;

 private:
  std::vector<Cost> costs_;
};

}  // namespace mpc
