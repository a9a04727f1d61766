#include "problems/costs/state_regularisation.h"

#include "problems/keys.h"

namespace mpc {

StateRegularisation::StateRegularisation(Vec weights, Vec x_ref)
    : Residual(static_cast<int>(weights.size()), 0),
      s_(std::move(weights)),
      x_ref_(std::move(x_ref)) {}

nlohmann::json StateRegularisation::keys() const {
  return {{"state_w", std::vector<double>(s_.data(), s_.data() + s_.size())}};
}

std::shared_ptr<const Residual> makeStateRegularisation(Params& keys, const TermContext& context) {
  Vec s = keys::nonNegativeVector(keys, "state_w", context.state_w, 2 * context.dynamics.nv());
  return std::make_shared<StateRegularisation>(std::move(s), context.x_ref);
}

void StateRegularisation::calc(ResidualData& d, const NodePoint& p) const {
  d.r = s_.cwiseProduct(p.x - x_ref_);
}

void StateRegularisation::jacobians(ResidualData&, const NodePoint&, Mat& rx, Mat& ru) const {
  rx.setZero();
  rx.diagonal() = s_;
  ru.setZero();
}

void StateRegularisation::addVjp(ResidualData&, const NodePoint&, double c, const VecRef& g,
                                 CostDerivatives& out) const {
  out.lx += c * s_.cwiseProduct(g);
}

void StateRegularisation::addGaussNewton(ResidualData&, const NodePoint&, double c,
                                         CostDerivatives& out) const {
  out.lxx.diagonal() += c * s_.cwiseAbs2();
}

}  // namespace mpc
