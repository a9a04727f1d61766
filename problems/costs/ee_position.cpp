#include "problems/costs/ee_position.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "problems/costs/cost.h"

namespace mpc {

EePosition::EePosition(keys::Site site, double reaching_weight, double reaching_terminal_weight)
    : Residual(3, 0, {{site.id, false}}),
      site_(std::move(site.given)),
      reaching_(reaching_weight),
      reaching_terminal_(reaching_terminal_weight) {
  for (double w : {reaching_weight, reaching_terminal_weight})
    checkWeight(w, "ee_position: reaching");
}

std::unique_ptr<ResidualParams> EePosition::createParams() const {
  return std::make_unique<Params>();
}

nlohmann::json EePosition::keys() const {
  nlohmann::json j = {{"reaching_weight", reaching_},
                      {"reaching_terminal_weight", reaching_terminal_}};
  // Left out when not given: it follows ee_site then.
  if (!site_.empty()) j["site"] = site_;
  return j;
}

std::shared_ptr<const Residual> makeEePosition(Params& keys, const TermContext& context) {
  const double inf = std::numeric_limits<double>::infinity();
  keys::Site site = keys::site(keys, "site", context.dynamics.model());
  const double reaching = keys.number("reaching_weight", 1.0, 0, inf);
  const double terminal = keys.number("reaching_terminal_weight", 10 * context.dt_s, 0, inf);
  return std::make_shared<EePosition>(std::move(site), reaching, terminal);
}

void EePosition::calc(ResidualData& d, const NodePoint& p) const {
  d.r = p.dyn.frame(d.frames[0]).pos - static_cast<const Params&>(*d.params).target;
}

void EePosition::jacobians(ResidualData& d, const NodePoint& p, Mat& rx, Mat& ru) const {
  const Matrix3X& jac = p.dyn.frame(d.frames[0]).jac;
  rx.setZero();
  rx.leftCols(jac.cols()) = jac;
  ru.setZero();
}

void EePosition::addVjp(ResidualData& d, const NodePoint& p, double c, const VecRef& g,
                        CostDerivatives& out) const {
  const Matrix3X& jac = p.dyn.frame(d.frames[0]).jac;
  out.lx.head(jac.cols()).noalias() +=
      c * jac.transpose() * Eigen::Map<const Eigen::Vector3d>(g.data());
}

void EePosition::addGaussNewton(ResidualData& d, const NodePoint& p, double c,
                                CostDerivatives& out) const {
  const Matrix3X& jac = p.dyn.frame(d.frames[0]).jac;
  const Eigen::Index nv = jac.cols();
  out.lxx.topLeftCorner(nv, nv).noalias() += c * jac.transpose() * jac;
}

}  // namespace mpc
