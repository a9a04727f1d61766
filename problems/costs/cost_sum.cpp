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

std::vector<CostData> CostSum::createData(bool terminal) const {
  std::vector<CostData> d;
  d.reserve(costs_.size());
  for (const Cost& c : costs_) d.push_back(c.createData(terminal));
  return d;
}

// A term whose weight is 0 at the node is skipped, so it reads nothing there
// (no orientation is computed while its term is off, no NaN of it enters).
double CostSum::value(std::vector<CostData>& d, const NodePoint& p, TermValues* terms) const {
  double sum = 0;
  if (terms) *terms = TermValues{{}, size()};
  for (int i = 0; i < size(); ++i) {
    if (d[i].weight == 0) continue;
    const double v = costs_[i].value(d[i], p);
    if (terms) terms->value[i] = v;
    sum += v;
  }
  return sum;
}

void CostSum::addGradient(std::vector<CostData>& d, const NodePoint& p, double scale,
                          CostDerivatives& out, TermSet which) const {
  for (int i = 0; i < size(); ++i) {
    if (d[i].weight == 0) continue;
    const bool site_jacobians = !costs_[i].residual().sites().empty();
    if ((which == TermSet::WithoutSiteJacobians && site_jacobians) ||
        (which == TermSet::SiteJacobiansOnly && !site_jacobians))
      continue;
    costs_[i].addGradient(d[i], p, scale, out);
  }
}

void CostSum::gaussNewton(std::vector<CostData>& d, const NodePoint& p, double scale,
                          CostDerivatives& out) const {
  out.lxx.setZero();
  out.luu.setZero();
  out.lux.setZero();
  for (int i = 0; i < size(); ++i)
    if (d[i].weight > 0) costs_[i].addGaussNewton(d[i], p, scale, out);
}

}  // namespace mpc
