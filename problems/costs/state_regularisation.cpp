#include "problems/costs/state_regularisation.h"

namespace mpc {

StateRegularisation::StateRegularisation(Vec weights, Vec x_ref)
    : Residual(static_cast<int>(weights.size()), 0),
      s_(std::move(weights)),
      x_ref_(std::move(x_ref)) {}

void StateRegularisation::calc(ResidualData& d, const NodePoint& p) const {
  d.r = s_.cwiseProduct(p.x - x_ref_);
}

void StateRegularisation::jacobians(ResidualData&, const NodePoint&, Mat& rx, Mat& ru) const {
  rx.setZero();
  rx.diagonal() = s_;
  ru.setZero();
}

void StateRegularisation::addVjp(ResidualData&, const NodePoint&, double c, const Vec& g,
                                 CostDerivatives& out) const {
  out.lx += c * s_.cwiseProduct(g);
}

void StateRegularisation::addGaussNewton(ResidualData&, const NodePoint&, double c,
                                         CostDerivatives& out) const {
  out.lxx.diagonal() += c * s_.cwiseAbs2();
}

}  // namespace mpc
