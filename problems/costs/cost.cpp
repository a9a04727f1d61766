#include "problems/costs/cost.h"

#include <cmath>
#include <stdexcept>

namespace mpc {

CostDerivatives::CostDerivatives(int nx, int nu)
    : lx(Vec::Zero(nx)),
      lu(Vec::Zero(nu)),
      lg(Vec::Zero(nu)),
      lxx(Mat::Zero(nx, nx)),
      luu(Mat::Zero(nu, nu)),
      lux(Mat::Zero(nu, nx)) {}

void checkWeight(double weight, const std::string& where) {
  if (!(std::isfinite(weight) && weight >= 0))
    throw std::invalid_argument(where + ": weights must be finite and >= 0");
}

Cost::Cost(std::string type, std::string name, std::shared_ptr<const Residual> residual,
           double running_weight, double terminal_weight)
    : type_(std::move(type)),
      name_(std::move(name)),
      residual_(std::move(residual)),
      running_weight_(running_weight),
      terminal_weight_(terminal_weight) {
  for (double w : {running_weight, terminal_weight}) checkWeight(w, "ocp.costs." + name_);
  if (!hasTerminal() && terminal_weight != 0)
    throw std::invalid_argument("ocp.costs." + name_ +
                                ".terminal_weight: the term has no terminal part (it needs u)");
}

double Cost::value(double weight, ResidualData& d, const NodePoint& p) const {
  residual_->calc(d, p);
  const Vec& r = d.r;
  // A 3-vector (the end-effector residuals) takes Eigen's fixed-size,
  // unrolled sum, as the residuals' products with it do: faster, and the sum
  // in the order the OCP had before its terms became a list.
  const double squared =
      r.size() == 3 ? Eigen::Map<const Eigen::Vector3d>(r.data()).squaredNorm() : r.squaredNorm();
  return 0.5 * weight * squared;
}

void Cost::addGradient(double weight, ResidualData& d, const NodePoint& p, double scale,
                       CostDerivatives& out) const {
  residual_->calc(d, p);
  // The quadratic activation's gradient is r itself.
  residual_->addVjp(d, p, scale * weight, d.r, out);
}

void Cost::addGaussNewton(double weight, ResidualData& d, const NodePoint& p, double scale,
                          CostDerivatives& out) const {
  residual_->addGaussNewton(d, p, scale * weight, out);
}

}  // namespace mpc
