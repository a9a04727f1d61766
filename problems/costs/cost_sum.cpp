#include "problems/costs/cost_sum.h"

#include "problems/costs/terms.h"

namespace mpc {

double TermValues::total() const {
  double sum = 0;
  for (int i = 0; i < size; ++i) sum += value[i];
  return sum;
}

CostSum::CostSum(std::vector<Cost> terms) : costs_(std::move(terms)) { checkTermList(costs_); }

int CostSum::index(std::string_view name) const {
  for (int i = 0; i < size(); ++i)
    if (costs_[i].name() == name) return i;
  return -1;
}

NodeTerms CostSum::createTerms(bool terminal) const {
  NodeTerms node;
  for (const Cost& c : costs_) {
    node.weights.push_back(c.weight(terminal));
    node.params.push_back(c.residual().createParams());
  }
  return node;
}

TermData CostSum::createData(const NodeTerms& node,
                             const std::vector<std::vector<int>>& frames) const {
  TermData d;
  d.reserve(costs_.size());
  for (int i = 0; i < size(); ++i) {
    d.push_back(costs_[i].residual().createData());
    d[i]->frames = frames[i];
    d[i]->params = node.params[i].get();
  }
  return d;
}

// A term whose weight is 0 at the node is skipped, so it reads nothing there
// (no orientation is computed while its term is off, no NaN of it enters).
double CostSum::value(const NodeTerms& node, TermData& d, const NodePoint& p,
                      TermValues* terms) const {
  double sum = 0;
  if (terms) *terms = TermValues{{}, size()};
  for (int i = 0; i < size(); ++i) {
    const double w = node.weights[i];
    if (w == 0) continue;
    const double v = costs_[i].value(w, *d[i], p);
    if (terms) terms->value[i] = v;
    sum += v;
  }
  return sum;
}

void CostSum::addGradient(const NodeTerms& node, TermData& d, const NodePoint& p, double scale,
                          CostDerivatives& out, TermSet which) const {
  for (int i = 0; i < size(); ++i) {
    const double w = node.weights[i];
    if (w == 0) continue;
    const bool site_jacobians = !costs_[i].residual().sites().empty();
    if ((which == TermSet::WithoutSiteJacobians && site_jacobians) ||
        (which == TermSet::SiteJacobiansOnly && !site_jacobians))
      continue;
    costs_[i].addGradient(w, *d[i], p, scale, out);
  }
}

void CostSum::gaussNewton(const NodeTerms& node, TermData& d, const NodePoint& p, double scale,
                          CostDerivatives& out) const {
  out.lxx.setZero();
  out.luu.setZero();
  out.lux.setZero();
  for (int i = 0; i < size(); ++i)
    if (node.weights[i] > 0) costs_[i].addGaussNewton(node.weights[i], *d[i], p, scale, out);
}

}  // namespace mpc
