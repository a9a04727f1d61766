// A cost term: a named residual under the quadratic activation, weighted per
// node (Crocoddyl's cost model over a residual model):
//   l(x, u) = w/2 |r(x, u)|^2,  l_x = w R_x^T r,  Gauss-Newton l_xx = w R_x^T R_x,
// w the node's weight (0 switches the term off there). A per-entry weighting
// belongs in the residual (the state term's r = s .* (x - x_ref)), so that the
// activation stays 1/2 |r|^2; another activation would be one more class here.
#pragma once

#include <memory>
#include <string>

#include "problems/residual.h"

namespace mpc {

// The one rule for a cost weight, a term's or a residual's own: finite and
// >= 0. Throws std::invalid_argument "where: weights must be finite and >= 0".
void checkWeight(double weight, const std::string& where);

// One entry of the OCP's term list (ocp.costs): immutable, and cheap to copy
// (OCPs built from the same settings share the residual).
class Cost {
 public:
  // type: the registry's name of the residual (problems/costs/terms.h); name:
  // the term's own, unique in its list (the metrics' and the CSV's). Throws
  // std::invalid_argument naming ocp.costs.<name> on a negative or non-finite
  // weight, or a nonzero terminal weight for a residual that needs u.
  Cost(std::string type, std::string name, std::shared_ptr<const Residual> residual,
       double running_weight, double terminal_weight);

  const std::string& type() const { return type_; }
  const std::string& name() const { return name_; }
  const Residual& residual() const { return *residual_; }
  // The weight every node starts with (a task may change it per node).
  double weight(bool terminal) const { return terminal ? terminal_weight_ : running_weight_; }
  // A term that needs u has no terminal part: its terminal weight is 0.
  bool hasTerminal() const { return !(residual_->needs() & kNeedsControl); }

  // The value, gradient and Gauss-Newton Hessian at p under the node's
  // weight, times scale (dt for a running node); d is the residual's data
  // there. addGaussNewton follows addGradient at p.
  double value(double weight, ResidualData& d, const NodePoint& p) const;
  void addGradient(double weight, ResidualData& d, const NodePoint& p, double scale,
                   CostDerivatives& out) const;
  void addGaussNewton(double weight, ResidualData& d, const NodePoint& p, double scale,
                      CostDerivatives& out) const;

 private:
  std::string type_, name_;
  std::shared_ptr<const Residual> residual_;
  double running_weight_, terminal_weight_;
};

}  // namespace mpc
