#include "problems/costs/joint_velocity.h"

#include "problems/keys.h"

namespace mpc {

JointVelocity::JointVelocity(Vec weights)
    : Residual(static_cast<int>(weights.size()), 0), s_(std::move(weights)) {}

nlohmann::json JointVelocity::keys() const {
  return {{"velocity_w", std::vector<double>(s_.data(), s_.data() + s_.size())}};
}

std::shared_ptr<const Residual> makeJointVelocity(Params& keys, const TermContext& context) {
  const int nv = context.dynamics.nv();
  return std::make_shared<JointVelocity>(
      keys::nonNegativeVector(keys, "velocity_w", Vec::Ones(nv), nv));
}

// x = (q, v): the residual reads the state's second half.
void JointVelocity::calc(ResidualData& d, const NodePoint& p) const {
  d.r = s_.cwiseProduct(p.x.tail(size()));
}

void JointVelocity::jacobians(ResidualData&, const NodePoint&, Mat& rx, Mat& ru) const {
  rx.setZero();
  rx.rightCols(size()).diagonal() = s_;
  ru.setZero();
}

void JointVelocity::addVjp(ResidualData&, const NodePoint&, double c, const VecRef& g,
                           CostDerivatives& out) const {
  out.lx.tail(size()) += c * s_.cwiseProduct(g);
}

void JointVelocity::addGaussNewton(ResidualData&, const NodePoint&, double c,
                                   CostDerivatives& out) const {
  out.lxx.diagonal().tail(size()) += c * s_.cwiseAbs2();
}

}  // namespace mpc
