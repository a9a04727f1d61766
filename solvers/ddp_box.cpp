#include "solvers/ddp_box.h"

#include <cmath>

namespace mpc {

namespace {
// Crocoddyl's BoxQP defaults (its line search takes ten steps down to 0.1).
constexpr int kQpMaxIter = 100;
constexpr double kQpThGrad = 1e-9;
constexpr double kQpAccept = 0.1;  // Armijo's fraction of the predicted decrease
constexpr double kQpAlphaMin = 1.0 / 1024;
}  // namespace

double DdpBoxSolver::qpValue(const Mat& Quu, const Vec& Qu, const Vec& x) {
  Hx_.noalias() = Quu * x;
  return Qu.dot(x) + 0.5 * x.dot(Hx_);
}

bool DdpBoxSolver::factoriseFree(const Mat& Quu) {
  H_free_ = Quu;
  for (int i = 0; i < x_.size(); ++i) {
    free_[i] = !((x_[i] <= lower_[i] && g_[i] > 0) || (x_[i] >= upper_[i] && g_[i] < 0));
    if (free_[i]) continue;
    H_free_.row(i).setZero();
    H_free_.col(i).setZero();
    H_free_(i, i) = 1;
  }
  llt_.compute(H_free_);
  return llt_.info() == Eigen::Success;
}

bool DdpBoxSolver::nodeStep(const Ocp& ocp, const Vec& u, const Mat& Quu, const Vec& Qu,
                            const Mat& Qux, Vec& k, Mat& K, bool& clamped) {
  if (!DdpSolver::nodeStep(ocp, u, Quu, Qu, Qux, k, K, clamped)) return false;
  const ControlBounds& b = ocp.controlBounds();
  if (!b.enabled()) return true;
  const int nu = static_cast<int>(u.size());
  if (x_.size() != nu) {  // sized once per nu
    for (Vec* v : {&lower_, &upper_, &x_, &g_, &dx_, &x_try_, &Hx_}) v->setZero(nu);
    free_.setConstant(nu, true);
    H_free_.setIdentity(nu, nu);
    llt_.compute(H_free_);  // sizes it with a set status (see DdpSolver::allocate)
  }
  if (rhs_.rows() != nu || rhs_.cols() != Qux.cols()) rhs_.setZero(nu, Qux.cols());
  lower_ = b.lower - u;
  upper_ = b.upper - u;
  if ((k.array() >= lower_.array()).all() && (k.array() <= upper_.array()).all()) return true;

  clamped = true;
  x_ = k.cwiseMax(lower_).cwiseMin(upper_);
  for (int it = 0; it < kQpMaxIter; ++it) {
    g_ = Qu;
    g_.noalias() += Quu * x_;
    if (!factoriseFree(Quu)) return false;
    double free_squared = 0;
    for (int i = 0; i < nu; ++i) free_squared += free_[i] ? g_[i] * g_[i] : 0;
    if (std::sqrt(free_squared) <= kQpThGrad) break;
    // Newton on the free block; the clamped entries of dx stay zero.
    for (int i = 0; i < nu; ++i) dx_[i] = free_[i] ? -g_[i] : 0;
    llt_.solveInPlace(dx_);
    const double value = qpValue(Quu, Qu, x_);
    bool accepted = false;
    for (double alpha = 1; alpha >= kQpAlphaMin && !accepted; alpha *= 0.5) {
      x_try_ = x_ + alpha * dx_;
      x_try_ = x_try_.cwiseMax(lower_).cwiseMin(upper_);
      accepted = value - qpValue(Quu, Qu, x_try_) >= kQpAccept * g_.dot(x_ - x_try_);
    }
    if (!accepted) break;
    x_.swap(x_try_);
  }
  // The gains of the free block at the solution; clamped rows get none.
  g_ = Qu;
  g_.noalias() += Quu * x_;
  if (!factoriseFree(Quu)) return false;
  k = x_;
  rhs_ = -Qux;
  for (int i = 0; i < nu; ++i)
    if (!free_[i]) rhs_.row(i).setZero();
  llt_.solveInPlace(rhs_);
  K = rhs_;
  return true;
}

}  // namespace mpc
