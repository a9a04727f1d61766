#include "problems/ocp.h"

#include <cmath>
#include <stdexcept>

namespace mpc {

void resolveDerivedWeights(OcpSettings& settings) {
  if (!(settings.dt_s > 0)) throw std::invalid_argument("ocp.dt_s must be > 0");
  CostWeights& w = settings.weights;
  if (!w.ee_reaching_terminal) w.ee_reaching_terminal = 10 * settings.dt_s;
  if (!w.state_reg_terminal) w.state_reg_terminal = w.state_reg * settings.dt_s;
}

Vec paperInitialConfiguration() {
  Vec q0(7);
  q0 << 0, 1.0471975511965976, 0, -1.1344640137963142, 0.2, 0.7853981633974483, 0;
  return q0;
}

Vec paperStateWeights() {
  Vec s(14);
  s << 20, 20, 20, 10, 10, 10, 10, 2, 2, 2, 2, 2, 2, 2;
  return s;
}

NodeData::NodeData(std::unique_ptr<DynamicsData> dynamics, int nx, int nu)
    : dyn(std::move(dynamics)),
      lx(Vec::Zero(nx)),
      lu(Vec::Zero(nu)),
      lxx(Mat::Zero(nx, nx)),
      luu(Mat::Zero(nu, nu)),
      lux(Mat::Zero(nu, nx)),
      weighted_gravity_dq(Mat::Zero(nu, nu)),
      state_residual(Vec::Zero(nx)),
      torque_residual(Vec::Zero(nu)) {}

namespace {
// Takes the message as a C string: building a std::string per call would
// allocate on every control cycle (setInitialState, setTarget).
void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}
}  // namespace

Ocp::Ocp(std::shared_ptr<const DynamicsProvider> dynamics, OcpSettings settings)
    : dynamics_(std::move(dynamics)),
      settings_(std::move(settings)),
      nv_(dynamics_->nv()),
      constraints_(settings_.constraints, nv_),
      scratch_(dynamics_->createData(), 2 * nv_, nv_),
      lambda_(2 * nv_),
      lambda_next_(2 * nv_) {
  const int n = nv_;
  require(settings_.horizon >= 1, "ocp.horizon must be >= 1");
  resolveDerivedWeights(settings_);
  CostWeights& w = settings_.weights;
  if (w.state_w.size() == 0) {
    require(n == 7, "ocp.weights.state_w has no default for a model with nv != 7");
    w.state_w = paperStateWeights();
  }
  if (w.torque_w.size() == 0) w.torque_w = Vec::Ones(n);
  if (settings_.x_ref.size() == 0) {
    require(n == 7, "ocp.x_ref has no default for a model with nv != 7");
    settings_.x_ref = Vec::Zero(14);
    settings_.x_ref.head(7) = paperInitialConfiguration();
  }
  require(w.state_w.size() == 2 * n, "ocp.weights.state_w needs nx entries");
  require(w.torque_w.size() == n, "ocp.weights.torque_w needs nu entries");
  require(settings_.x_ref.size() == 2 * n, "ocp.x_ref needs nx entries");
  for (double v : {w.ee_tracking, w.ee_tracking_terminal, w.ee_reaching, *w.ee_reaching_terminal,
                   w.state_reg, *w.state_reg_terminal, w.torque_reg})
    require(std::isfinite(v) && v >= 0, "ocp.weights: weights must be finite and >= 0");

  x0_ = settings_.x_ref;
  const int N = settings_.horizon;
  targets_.assign(N + 1, Eigen::Vector3d::Zero());
  tracking_w_.assign(N + 1, w.ee_tracking);
  tracking_w_[N] = w.ee_tracking_terminal;
  nodes_.reserve(N + 1);
  for (int k = 0; k <= N; ++k) nodes_.emplace_back(dynamics_->createData(), 2 * n, n);
}

void Ocp::setInitialState(const VecRef& x0) {
  if (x0.size() != nx())
    throw std::invalid_argument("initial state needs nx = " + std::to_string(nx()) + " entries");
  require(x0.allFinite(), "initial state is not finite");
  x0_ = x0;
  derivatives_current_ = false;
}

void Ocp::setTarget(int node, const Eigen::Vector3d& p) {
  require(node >= 0 && node <= horizon(), "target node out of range");
  targets_[node] = p;
  derivatives_current_ = false;
}

void Ocp::setTrackingWeight(int node, double weight) {
  require(node >= 0 && node <= horizon(), "tracking weight node out of range");
  require(std::isfinite(weight) && weight >= 0, "tracking weight must be finite and >= 0");
  tracking_w_[node] = weight;
  derivatives_current_ = false;
}

CostTerms Ocp::terms(NodeData& n, const VecRef& x, const VecRef& u,
                     const Eigen::Vector3d& target, double tracking_weight,
                     bool terminal) const {
  const CostWeights& w = settings_.weights;
  CostTerms c;
  if (tracking_weight > 0)
    c.ee_tracking = 0.5 * tracking_weight * (n.dyn->ee_pos - target).squaredNorm();
  n.state_residual = w.state_w.cwiseProduct(x - settings_.x_ref);
  c.state_reg = 0.5 * (terminal ? *w.state_reg_terminal : w.state_reg) *
                n.state_residual.squaredNorm();
  if (!terminal) {
    n.torque_residual = w.torque_w.cwiseProduct(u - n.dyn->gravity);
    c.torque_reg = 0.5 * w.torque_reg * n.torque_residual.squaredNorm();
  }
  return c;
}

double Ocp::step(int k, const VecRef& x, const VecRef& u, Vec& x_next) {
  NodeData& n = nodes_[k];
  dynamics_->calc(*n.dyn, x, u, dt());
  x_next = n.dyn->x_next;
  return dt() * terms(n, x, u, targets_[k], tracking_w_[k], false).total();
}

double Ocp::terminalCost(const VecRef& x) {
  NodeData& n = nodes_[horizon()];
  dynamics_->kinematics(*n.dyn, x.head(nv_), false);
  return terms(n, x, x.head(0), targets_[horizon()], tracking_w_[horizon()], true).total();
}

double Ocp::rollout(const std::vector<Vec>& us, std::vector<Vec>& xs) {
  const int N = horizon();
  xs[0] = x0_;
  double cost = 0;
  for (int k = 0; k < N; ++k) cost += step(k, xs[k], us[k], xs[k + 1]);
  return cost + terminalCost(xs[N]);
}

// Residuals as terms() leaves them, then l_x = sum_i w_i J_i^T W_i r_i.
void Ocp::stateGradient(NodeData& n, const VecRef& x, int k, bool terminal) const {
  const CostWeights& w = settings_.weights;
  const double ee_w = tracking_w_[k];
  const double x_w = terminal ? *w.state_reg_terminal : w.state_reg;
  const double scale = terminal ? 1.0 : dt();
  const DynamicsData& d = *n.dyn;
  n.state_residual = w.state_w.cwiseProduct(x - settings_.x_ref);
  n.lx = (scale * x_w) * w.state_w.cwiseProduct(n.state_residual);
  if (ee_w > 0) n.lx.head(nv_).noalias() += (scale * ee_w) * d.ee_jac.transpose() *
                                              (d.ee_pos - targets_[k]);
}

void Ocp::torqueGradient(NodeData& n, const VecRef& u) const {
  const CostWeights& w = settings_.weights;
  n.torque_residual = w.torque_w.cwiseProduct(u - n.dyn->gravity);
  n.lu = (dt() * w.torque_reg) * w.torque_w.cwiseProduct(n.torque_residual);
}

void Ocp::costDerivatives(NodeData& n, const VecRef& x, const VecRef& u, int k, bool terminal,
                          bool hessians) const {
  const CostWeights& w = settings_.weights;
  const int nv = nv_;
  const double ee_w = tracking_w_[k];
  const double x_w = terminal ? *w.state_reg_terminal : w.state_reg;
  const double scale = terminal ? 1.0 : dt();
  const DynamicsData& d = *n.dyn;

  stateGradient(n, x, k, terminal);
  if (!terminal) {
    torqueGradient(n, u);
    // r_u = t .* (u - g(q)): d r_u / dq = -t .* dg/dq.
    n.lx.head(nv).noalias() -= d.gravity_dq.transpose() * n.lu;
  }
  if (!hessians) return;

  n.lxx.setZero();
  n.lxx.diagonal() = (scale * x_w) * w.state_w.cwiseAbs2();
  if (ee_w > 0)
    n.lxx.topLeftCorner(nv, nv).noalias() += (scale * ee_w) * d.ee_jac.transpose() * d.ee_jac;
  if (terminal) return;
  const double u_w = scale * w.torque_reg;
  n.weighted_gravity_dq.noalias() = (u_w * w.torque_w.cwiseAbs2()).asDiagonal() * d.gravity_dq;
  n.lxx.topLeftCorner(nv, nv).noalias() += d.gravity_dq.transpose() * n.weighted_gravity_dq;
  n.luu.setZero();
  n.luu.diagonal() = u_w * w.torque_w.cwiseAbs2();
  n.lux.leftCols(nv) = -n.weighted_gravity_dq;
  n.lux.rightCols(nv).setZero();
}

void Ocp::calcDiff(const std::vector<Vec>& xs, const std::vector<Vec>& us, bool hessians) {
  const int N = horizon();
  for (int k = 0; k < N; ++k) {
    dynamics_->calcDiff(*nodes_[k].dyn, xs[k], us[k], dt());
    costDerivatives(nodes_[k], xs[k], us[k], k, false, hessians);
  }
  dynamics_->kinematics(*nodes_[N].dyn, xs[N].head(nv_), true);
  costDerivatives(nodes_[N], xs[N], xs[N].head(0), N, true, hessians);
  derivatives_current_ = true;
}

void Ocp::costDerivatives(int k, const VecRef& x, const VecRef& u, bool hessians) {
  if (!derivatives_current_)
    throw std::logic_error("Ocp::costDerivatives needs calcDiff after the last change");
  costDerivatives(nodes_[k], x, u, k, k == horizon(), hessians);
}

void Ocp::gradient(std::vector<Vec>& grad) {
  if (!derivatives_current_)
    throw std::logic_error("Ocp::gradient needs calcDiff after the last change of x0 or targets");
  const int N = horizon();
  lambda_next_ = nodes_[N].lx;
  for (int k = N - 1; k >= 0; --k) {
    const NodeData& n = nodes_[k];
    grad[k] = n.lu;
    grad[k].noalias() += n.dyn->fu.transpose() * lambda_next_;
    lambda_ = n.lx;
    lambda_.noalias() += n.dyn->fx.transpose() * lambda_next_;
    lambda_.swap(lambda_next_);
  }
}

double Ocp::gradient(const std::vector<Vec>& xs, const std::vector<Vec>& us, std::vector<Vec>& grad,
                     const StateGradientHook* hook) {
  const int N = horizon();
  derivatives_current_ = false;
  NodeData& last = nodes_[N];
  dynamics_->kinematics(*last.dyn, xs[N].head(nv_), true);
  stateGradient(last, xs[N], N, true);
  if (hook) hook->addStateGradient(N, *last.dyn, xs[N], last.lx);
  lambda_next_ = last.lx;
  double squared = 0;
  for (int k = N - 1; k >= 0; --k) {
    NodeData& n = nodes_[k];
    // rho = lu needs g(q) before the products; they leave the ee_jac that lx needs.
    dynamics_->ensureCalc(*n.dyn, xs[k], us[k], dt());
    torqueGradient(n, us[k]);
    dynamics_->vjp(*n.dyn, xs[k], us[k], dt(), lambda_next_, n.lu, lambda_, grad[k]);
    stateGradient(n, xs[k], k, false);
    if (hook && k > 0) hook->addStateGradient(k, *n.dyn, xs[k], n.lx);
    grad[k] += n.lu;
    lambda_ += n.lx;
    lambda_.swap(lambda_next_);
    squared += grad[k].squaredNorm();
  }
  return std::sqrt(squared);
}

CostTerms Ocp::runningTerms(const VecRef& x, const VecRef& u, const Eigen::Vector3d& target,
                            double tracking_weight) {
  require(std::isfinite(tracking_weight) && tracking_weight >= 0,
          "tracking weight must be finite and >= 0");
  dynamics_->calc(*scratch_.dyn, x, u, dt());
  return terms(scratch_, x, u, target, tracking_weight, false);
}

Vec Ocp::gravity(const VecRef& q) {
  Vec x = Vec::Zero(nx());
  x.head(nv_) = q;
  dynamics_->calc(*scratch_.dyn, x, Vec::Zero(nu()), dt());
  return scratch_.dyn->gravity;
}

}  // namespace mpc
