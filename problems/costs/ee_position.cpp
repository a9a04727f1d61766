#include "problems/costs/ee_position.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "problems/costs/cost.h"

namespace mpc {

EePosition::EePosition(double reaching_weight, double reaching_terminal_weight)
    : Residual(3, kNeedsSitePosition),
      reaching_(reaching_weight),
      reaching_terminal_(reaching_terminal_weight) {
  for (double w : {reaching_weight, reaching_terminal_weight})
    checkWeight(w, "ee_position: reaching");
}

std::unique_ptr<ResidualData> EePosition::createData() const { return std::make_unique<Data>(); }

nlohmann::json EePosition::keys() const {
  return {{"reaching_weight", reaching_}, {"reaching_terminal_weight", reaching_terminal_}};
}

std::shared_ptr<const Residual> makeEePosition(Params& keys, const TermContext& context) {
  const double inf = std::numeric_limits<double>::infinity();
  const double reaching = keys.number("reaching_weight", 1.0, 0, inf);
  const double terminal = keys.number("reaching_terminal_weight", 10 * context.dt_s, 0, inf);
  return std::make_shared<EePosition>(reaching, terminal);
}

void EePosition::calc(ResidualData& d, const NodePoint& p) const {
  d.r = p.dyn.ee_pos - static_cast<const Data&>(d).target;
}

void EePosition::jacobians(ResidualData&, const NodePoint& p, Mat& rx, Mat& ru) const {
  rx.setZero();
  rx.leftCols(p.dyn.ee_jac.cols()) = p.dyn.ee_jac;
  ru.setZero();
}

void EePosition::addVjp(ResidualData&, const NodePoint& p, double c, const VecRef& g,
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
