#include "problems/costs/torque_regularisation.h"

#include "problems/keys.h"

namespace mpc {

namespace {
struct TorqueData : ResidualData {
  explicit TorqueData(int nv) : ResidualData(nv), weighted_gravity_dq(Mat::Zero(nv, nv)) {}
  Mat weighted_gravity_dq;  // c t^2 .* dg/dq
};
}  // namespace

TorqueRegularisation::TorqueRegularisation(Vec weights)
    : Residual(static_cast<int>(weights.size()), kNeedsGravity | kNeedsControl),
      t_(std::move(weights)) {}

std::unique_ptr<ResidualData> TorqueRegularisation::createData() const {
  return std::make_unique<TorqueData>(size());
}

nlohmann::json TorqueRegularisation::keys() const {
  return {{"torque_w", std::vector<double>(t_.data(), t_.data() + t_.size())}};
}

std::shared_ptr<const Residual> makeTorqueRegularisation(Params& keys, const TermContext& context) {
  const int nv = context.dynamics.nv();
  const Vec fallback = context.torque_w.size() ? context.torque_w : Vec::Ones(nv);
  return std::make_shared<TorqueRegularisation>(
      keys::nonNegativeVector(keys, "torque_w", fallback, nv));
}

void TorqueRegularisation::calc(ResidualData& d, const NodePoint& p) const {
  d.r = t_.cwiseProduct(p.u - p.dyn.gravity);
}

void TorqueRegularisation::jacobians(ResidualData&, const NodePoint& p, Mat& rx, Mat& ru) const {
  const int nv = size();
  rx.setZero();
  rx.leftCols(nv) = -(t_.asDiagonal() * p.dyn.gravity_dq);
  ru.setZero();
  ru.diagonal() = t_;
}

void TorqueRegularisation::addVjp(ResidualData&, const NodePoint&, double c, const VecRef& g,
                                  CostDerivatives& out) const {
  out.lg += c * t_.cwiseProduct(g);
}

// R = (-t .* dg/dq, 0, diag(t)): R^T R has t^2 .* dg/dq in lux and dg/dq^T t^2 .* dg/dq in lxx.
void TorqueRegularisation::addGaussNewton(ResidualData& data, const NodePoint& p, double c,
                                          CostDerivatives& out) const {
  auto& d = static_cast<TorqueData&>(data);
  const int nv = size();
  const Mat& gravity_dq = p.dyn.gravity_dq;
  d.weighted_gravity_dq.noalias() = (c * t_.cwiseAbs2()).asDiagonal() * gravity_dq;
  out.lxx.topLeftCorner(nv, nv).noalias() += gravity_dq.transpose() * d.weighted_gravity_dq;
  out.luu.diagonal() += c * t_.cwiseAbs2();
  out.lux.leftCols(nv) -= d.weighted_gravity_dq;
}

}  // namespace mpc
