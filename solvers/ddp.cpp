#include "solvers/ddp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "solvers/budget.h"

namespace mpc {

const FieldTable<DdpSolver::Settings>& DdpSolver::fields() {
  using S = Settings;
  static const auto table =
      FieldTable<S>()
          // reg grows multiplicatively, so it needs a positive floor to grow from.
          .number("reg_min", &S::reg_min, 1e-9, in(1e-20, 1e20), "",
                  "the regularisation's floor")
          .number("reg_max", &S::reg_max, 1e9, between("reg_min", 1e20), "",
                  "the regularisation's cap")
          .number("reg_init", &S::reg_init, 1e-9, between("reg_min", "reg_max"), "",
                  "the first regularisation, at the start and after a reset")
          .number("reg_factor", &S::reg_factor, 10, in(1.1, 1e6), "",
                  "the regularisation's growth and shrink factor")
          .number("th_accept", &S::th_accept, 0.1, in(0, 1), "",
                  "the line search accepts when the decrease >= `th_accept` x the expected one")
          .number("th_grad", &S::th_grad, 1e-12, atLeast(0), "",
                  "below this expected decrease d1 a step is taken without the cost test")
          .number("alpha_min", &S::alpha_min, 1.0 / 512, in(1e-12, 1), "",
                  "the smallest line-search step (the default: Crocoddyl's ten steps 1 .. 2^-9)");
  return table;
}

void DdpSolver::setParameters(const nlohmann::json& params) {
  settings_ = fields().read(params, "solver.params");
  reg_ = settings_.reg_init;
}

nlohmann::json DdpSolver::parameters() const { return fields().write(settings_); }

std::vector<ParameterPart> DdpSolver::parameterDocs() const {
  return {{"ddp", fields().docs()}};
}

void DdpSolver::allocate(const Ocp& ocp) {
  const int N = ocp.horizon(), nx = ocp.nx(), nu = ocp.nu();
  if (static_cast<int>(K_.size()) == N && Qxx_.rows() == nx && Quu_.rows() == nu) return;
  K_.assign(N, Mat::Zero(nu, nx));
  k_.assign(N, Vec::Zero(nu));
  Vxx_.assign(N + 1, Mat::Zero(nx, nx));
  Vx_.assign(N + 1, Vec::Zero(nx));
  xs_try_.assign(N + 1, Vec::Zero(nx));
  us_try_.assign(N, Vec::Zero(nu));
  grad_.assign(N, Vec::Zero(nu));
  Qxx_.setZero(nx, nx);
  Quu_.setZero(nu, nu);
  Qux_.setZero(nu, nx);
  gains_.setZero(nu, nx + 1);
  fxT_Vxx_.setZero(nx, nx);
  fuT_Vxx_.setZero(nu, nx);
  Qx_.setZero(nx);
  Qu_.setZero(nu);
  Quu_k_.setZero(nu);
  dx_.setZero(nx);
  // Sized by factorising I, not by assigning Eigen::LLT<Mat>(nu): that
  // constructor leaves the factorisation's info unset, and the assignment
  // copies it (undefined: UBSan's invalid-enum-load finding).
  Quu_llt_.compute(Mat::Identity(nu, nu));
}

void DdpSolver::increaseRegularisation() {
  reg_ = std::min(reg_ * settings_.reg_factor, settings_.reg_max);
}

bool DdpSolver::nodeStep(const Ocp&, const Vec&, const Mat& Quu, const Vec& Qu, const Mat& Qux,
                         Vec& k, Mat& K, bool&) {
  const int nx = static_cast<int>(Qux.cols());
  Quu_llt_.compute(Quu);
  if (Quu_llt_.info() != Eigen::Success) return false;
  // One triangular solve for both right-hand sides is cheaper than two.
  gains_.leftCols(nx) = -Qux;
  gains_.col(nx) = -Qu;
  Quu_llt_.solveInPlace(gains_);
  K = gains_.leftCols(nx);
  k = gains_.col(nx);
  return true;
}

const ControlBounds& DdpSolver::bounds(const Ocp&) const { return unbounded(); }

bool DdpSolver::backwardPass(const Ocp& ocp, const OcpData& d, const Trajectory& t,
                             ObjectiveExtension* extension) {
  const int N = ocp.horizon();
  Vx_[N] = d.node(N).lx;
  Vxx_[N] = d.node(N).lxx;
  if (extension) extension->addGaussNewton(N, *d.node(N).dyn, t.xs[N], Vx_[N], Vxx_[N]);
  Vxx_[N].diagonal().array() += reg_;
  d1_ = d2_ = 0;
  for (int k = N - 1; k >= 0; --k) {
    const NodeData& n = d.node(k);
    const Mat& fx = n.dyn->fx;
    const Mat& fu = n.dyn->fu;
    fxT_Vxx_.noalias() = fx.transpose() * Vxx_[k + 1];
    fuT_Vxx_.noalias() = fu.transpose() * Vxx_[k + 1];
    Qx_ = n.lx;
    Qxx_ = n.lxx;
    if (extension && k > 0) extension->addGaussNewton(k, *n.dyn, t.xs[k], Qx_, Qxx_);
    Qx_.noalias() += fx.transpose() * Vx_[k + 1];
    Qu_ = n.lu;
    Qu_.noalias() += fu.transpose() * Vx_[k + 1];
    Qxx_.noalias() += fxT_Vxx_ * fx;
    Qux_ = n.lux;
    Qux_.noalias() += fuT_Vxx_ * fx;
    Quu_ = n.luu;
    Quu_.noalias() += fuT_Vxx_ * fu;
    Quu_.diagonal().array() += reg_;

    bool clamped = false;
    if (!nodeStep(ocp, t.us[k], Quu_, Qu_, Qux_, k_[k], K_[k], clamped)) return false;
    Quu_k_.noalias() = Quu_ * k_[k];
    d1_ += Qu_.dot(k_[k]);
    d2_ += k_[k].dot(Quu_k_);

    // Vx = Qx + K^T Qu + Qux^T k + K^T Quu k; the last two cancel when k is
    // the unconstrained minimiser. Vxx's update below holds for both: on the
    // free rows K^T Quu K = -K^T Qux, and the clamped rows of K are zero.
    Vx_[k] = Qx_;
    Vx_[k].noalias() += K_[k].transpose() * Qu_;
    if (clamped) {
      Vx_[k].noalias() += Qux_.transpose() * k_[k];
      Vx_[k].noalias() += K_[k].transpose() * Quu_k_;
    }
    Qxx_.noalias() += Qux_.transpose() * K_[k];
    // Symmetrised so rounding does not accumulate an antisymmetric part over the horizon.
    Vxx_[k] = 0.5 * (Qxx_ + Qxx_.transpose());
    Vxx_[k].diagonal().array() += reg_;
    // LLT lets NaN through (its pivot test is a comparison), so check what it
    // produced; a NaN or inf anywhere makes a sum non-finite, at a tenth of
    // allFinite()'s cost.
    if (!std::isfinite(Vx_[k].sum() + Vxx_[k].sum())) return false;
  }
  return true;
}

double DdpSolver::forwardPass(const Ocp& ocp, OcpData& d, const Trajectory& t, double alpha,
                              ObjectiveExtension* extension) {
  const int N = ocp.horizon();
  xs_try_[0] = ocp.initialState();
  double cost = 0, penalty = 0;
  for (int k = 0; k < N; ++k) {
    dx_ = xs_try_[k] - t.xs[k];
    us_try_[k] = t.us[k] + alpha * k_[k];
    us_try_[k].noalias() += K_[k] * dx_;
    clampToBounds(bounds(ocp), us_try_[k]);
    cost += ocp.step(d, k, xs_try_[k], us_try_[k], xs_try_[k + 1]);
    if (!std::isfinite(cost)) return cost;  // the rest of a blown-up rollout is wasted time
    // step() left x_k's kinematics in node k's data.
    if (extension && k > 0) penalty += extension->trialValue(k, *d.node(k).dyn, xs_try_[k]);
  }
  trial_cost_ = cost + ocp.terminalCost(d, xs_try_[N]);
  if (extension) penalty += extension->trialValue(N, *d.node(N).dyn, xs_try_[N]);
  return trial_cost_ + penalty;
}

const SolveResult& DdpSolver::solve(const Ocp& ocp, Trajectory& t, const Budget& budget) {
  return solve(ocp, t, budget, nullptr);
}

const SolveResult& DdpSolver::solve(const Ocp& ocp, Trajectory& t, const Budget& budget,
                                    ObjectiveExtension* extension) {
  const int N = ocp.horizon();
  if (static_cast<int>(t.us.size()) != N ||
      std::any_of(t.us.begin(), t.us.end(), [&](const Vec& u) { return u.size() != ocp.nu(); }))
    throw std::invalid_argument("trajectory.us: needs " + std::to_string(N) + " controls of " +
                                std::to_string(ocp.nu()) + " entries");
  OcpData& data = dataFor(ocp);
  SolveResult& result = result_;
  BudgetTracker tracker(budget, result);
  allocate(ocp);
  t.xs.resize(N + 1);
  for (Vec& u : t.us) clampToBounds(bounds(ocp), u);

  Stopwatch clock;
  double cost = ocp.rollout(data, t.us, t.xs);  // J; merit is what the line search compares
  double merit = cost;
  if (extension && std::isfinite(cost)) merit += extension->evaluate(data, t.xs);
  result.times.rollout_us += clock.lap();
  result.initial_cost = cost;
  double grad_norm = std::numeric_limits<double>::quiet_NaN();
  bool derivatives_current = false, gradient_current = false;
  if (!std::isfinite(cost)) tracker.diverged();
  for (int iteration = 0; tracker.mayStart(); ++iteration) {
    clock.lap();
    if (!derivatives_current) {
      ocp.calcDiff(data, t.xs, t.us, true);
      result.times.derivatives_us += clock.lap();
      derivatives_current = true;
      gradient_current = false;
    }
    if (!gradient_current) {
      ocp.gradientOverCalcDiff(data, grad_, t.xs, extension);
      grad_norm = projectedGradientNorm(bounds(ocp), t.us, grad_);
      gradient_current = true;
      if (!std::isfinite(grad_norm)) {
        result.times.algebra_us += clock.lap();
        tracker.diverged();
        break;
      }
    }
    // Before the convergence test, so a converged solve returns gains at its solution.
    bool direction = backwardPass(ocp, data, t, extension);
    while (!direction && reg_ < settings_.reg_max) {
      increaseRegularisation();
      direction = backwardPass(ocp, data, t, extension);
    }
    result.times.algebra_us += clock.lap();
    if (tracker.converged(grad_norm)) break;

    bool accepted = false;
    for (double alpha = 1; direction && alpha >= settings_.alpha_min; alpha *= 0.5) {
      const double trial = forwardPass(ocp, data, t, alpha, extension);
      if (!std::isfinite(trial)) continue;
      const double expected = -alpha * (d1_ + 0.5 * alpha * d2_);
      if (std::abs(d1_) < settings_.th_grad || merit - trial >= settings_.th_accept * expected) {
        t.xs.swap(xs_try_);
        t.us.swap(us_try_);
        cost = trial_cost_;
        merit = trial;
        accepted = true;
        break;
      }
    }
    if (extension) {
      // The accepted trial's rollout left its data in the nodes; a new
      // multiplier or penalty changes the merit and its gradient.
      if (accepted) extension->evaluate(data, t.xs);
      merit = cost + extension->iterationDone(iteration);
      gradient_current = false;
    }
    result.times.rollout_us += clock.lap();

    const bool stuck = !accepted && reg_ >= settings_.reg_max;
    if (accepted) {
      reg_ = std::max(reg_ / settings_.reg_factor, settings_.reg_min);
      derivatives_current = false;
    } else {
      increaseRegularisation();
    }
    tracker.record(cost, grad_norm);
    if (stuck) tracker.failed();
  }
  tracker.finish(cost, grad_norm);
  return result;
}

}  // namespace mpc
