#include "problems/costs/ee_position.h"

namespace mpc {

namespace {
struct EePositionData : ResidualData {
  EePositionData() : ResidualData(3), target(Eigen::Vector3d::Zero()) {}
  Eigen::Vector3d target;
};
}  // namespace

EePosition::EePosition() : Residual(3, kNeedsSitePosition) {}

std::unique_ptr<ResidualData> EePosition::createData() const {
  return std::make_unique<EePositionData>();
}

void EePosition::setTarget(ResidualData& d, const Eigen::Vector3d& p) {
  static_cast<EePositionData&>(d).target = p;
}

const Eigen::Vector3d& EePosition::target(const ResidualData& d) {
  return static_cast<const EePositionData&>(d).target;
}

void EePosition::calc(ResidualData& d, const NodePoint& p) const { d.r = p.dyn.ee_pos - target(d); }

void EePosition::jacobians(ResidualData&, const NodePoint& p, Mat& rx, Mat& ru) const {
  rx.setZero();
  rx.leftCols(p.dyn.ee_jac.cols()) = p.dyn.ee_jac;
  ru.setZero();
}

void EePosition::addVjp(ResidualData&, const NodePoint& p, double c, const Vec& g,
                        CostDerivatives& out) const {
  const Matrix3X& jac = p.dyn.ee_jac;
  out.lx.head(jac.cols()).noalias() +=
      c * jac.transpose() * Eigen::Map<const Eigen::Vector3d>(g.data());
}

void EePosition::addGaussNewton(ResidualData&, const NodePoint& p, double c,
                                CostDerivatives& out) const {
  const Matrix3X& jac = p.dyn.ee_jac;
  const Eigen::Index nv = jac.cols();
  out.lxx.topLeftCorner(nv, nv).noalias() += c * jac.transpose() * jac;
}

}  // namespace mpc
