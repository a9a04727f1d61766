#include "solvers/ipopt.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "solvers/budget.h"
#include "solvers/first_order.h"

namespace mpc {

struct IpoptSolver::Application {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> ipopt;
};

namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt reads a bound beyond its nlp_{lower,upper}_bound_inf (1e19) as none.
constexpr Number kNoBound = 2e19;

// The OCP as Ipopt's TNLP, in the variable order of ipopt.h: block k holds
// (u_k, x_{k+1}). Function values and derivatives are computed once per point
// Ipopt visits and shared by the eval_* calls at that point.
class OcpNlp : public Ipopt::TNLP {
 public:
  OcpNlp(const Ocp& ocp, OcpData& data, const Trajectory& start, bool gauss_newton,
         BudgetTracker& tracker, SolveResult& result)
      : ocp_(ocp),
        data_(data),
        start_(start),
        gauss_newton_(gauss_newton),
        tracker_(tracker),
        result_(result),
        N_(ocp.horizon()),
        nx_(ocp.nx()),
        nu_(ocp.nu()),
        block_(nx_ + nu_),
        mc_(ocp.constraints().dim()),
        xs_(start.xs),
        us_(start.us),
        f_(N_, Vec::Zero(nx_)) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = N_ * block_;
    m = N_ * (nx_ + mc_);
    nnz_jac_g = N_ * (nx_ * nu_ + nx_) + (N_ - 1) * nx_ * nx_ + N_ * mc_ * nx_;
    // Dense lower triangles of every luu and lxx (the OCP promises no
    // structure inside a block) and the lux blocks of x_1..x_{N-1}.
    const Index tri_u = nu_ * (nu_ + 1) / 2, tri_x = nx_ * (nx_ + 1) / 2;
    nnz_h_lag = gauss_newton_ ? N_ * (tri_u + tri_x) + (N_ - 1) * nu_ * nx_ : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    const ControlBounds& bounds = ocp_.controlBounds();
    for (int k = 0; k < N_; ++k) {
      for (int i = 0; i < nu_; ++i) {
        x_l[uIndex(k) + i] = bounds.enabled() ? bounds.lower[i] : -kNoBound;
        x_u[uIndex(k) + i] = bounds.enabled() ? bounds.upper[i] : kNoBound;
      }
      std::fill_n(x_l + xIndex(k + 1), nx_, -kNoBound);
      std::fill_n(x_u + xIndex(k + 1), nx_, kNoBound);
    }
    // The dynamics rows are equalities, the path constraints' g <= 0.
    std::fill_n(g_l, N_ * nx_, 0.0);
    std::fill_n(g_l + N_ * nx_, m - N_ * nx_, -kNoBound);
    std::fill_n(g_u, m, 0.0);
    return true;
  }

  bool get_starting_point(Index, bool init_x, Number* w, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (!init_x) return false;
    for (int k = 0; k < N_; ++k) {
      Eigen::Map<Vec>(w + uIndex(k), nu_) = start_.us[k];
      Eigen::Map<Vec>(w + xIndex(k + 1), nx_) = start_.xs[k + 1];
    }
    return true;
  }

  bool eval_f(Index, const Number* w, bool new_x, Number& obj_value) override {
    setPoint(w, new_x);
    if (!evaluate()) return false;
    obj_value = cost_;
    return true;
  }

  bool eval_g(Index, const Number* w, bool new_x, Index, Number* g) override {
    setPoint(w, new_x);
    if (!evaluate()) return false;
    // ocp.step and ocp.terminalCost left the frames' positions at x_1..x_N in data_.
    const ConstraintSet& constraints = ocp_.constraints();
    for (int k = 0; k < N_; ++k) {
      Eigen::Map<Vec>(g + k * nx_, nx_) = xs_[k + 1] - f_[k];
      if (mc_ > 0)
        constraints.calc(data_.constraints(), *data_.node(k + 1).dyn, xs_[k + 1],
                         Eigen::Map<Vec>(g + pathRow(k + 1), mc_));
    }
    return true;
  }

  bool eval_grad_f(Index, const Number* w, bool new_x, Number* grad_f) override {
    setPoint(w, new_x);
    if (!differentiate()) return false;
    for (int k = 0; k < N_; ++k) {
      Eigen::Map<Vec>(grad_f + uIndex(k), nu_) = data_.node(k).lu;
      Eigen::Map<Vec>(grad_f + xIndex(k + 1), nx_) = data_.node(k + 1).lx;
    }
    return true;
  }

  // Row block k: -f_x at x_k (k >= 1), -f_u at u_k, the identity at x_{k+1};
  // then the path constraints' dg/dx at x_1..x_N (dense blocks); the
  // structure and the values are written in the same order.
  bool eval_jac_g(Index, const Number* w, bool new_x, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      Index e = 0;
      const auto dense = [&](Index row, Index col, int n_rows, int n_cols) {
        for (int j = 0; j < n_cols; ++j)
          for (int i = 0; i < n_rows; ++i, ++e) {
            rows[e] = row + i;
            cols[e] = col + j;
          }
      };
      for (int k = 0; k < N_; ++k) {
        if (k > 0) dense(k * nx_, xIndex(k), nx_, nx_);
        dense(k * nx_, uIndex(k), nx_, nu_);
        for (int i = 0; i < nx_; ++i, ++e) {
          rows[e] = k * nx_ + i;
          cols[e] = xIndex(k + 1) + i;
        }
      }
      for (int k = 1; k <= N_ && mc_ > 0; ++k) dense(pathRow(k), xIndex(k), mc_, nx_);
      return true;
    }
    setPoint(w, new_x);
    if (!differentiate()) return false;
    Number* v = values;
    for (int k = 0; k < N_; ++k) {
      const DynamicsData& d = *data_.node(k).dyn;
      if (k > 0) {
        Eigen::Map<Mat>(v, nx_, nx_) = -d.fx;
        v += nx_ * nx_;
      }
      Eigen::Map<Mat>(v, nx_, nu_) = -d.fu;
      v += nx_ * nu_;
      std::fill_n(v, nx_, 1.0);
      v += nx_;
    }
    for (int k = 1; k <= N_ && mc_ > 0; ++k) {
      Eigen::Map<Mat> block(v, mc_, nx_);
      ocp_.constraints().jacobian(data_.constraints(), *data_.node(k).dyn, xs_[k], block);
      v += mc_ * nx_;
    }
    return true;
  }

  // Gauss-Newton: obj_factor times the cost's lxx, luu, lux; the multipliers
  // (the constraints' curvature) are ignored, see ipopt.h. Lower triangle:
  // every u_k comes after x_k, so lux (rows u_k, columns x_k) lies below it.
  bool eval_h(Index, const Number* w, bool new_x, Number obj_factor, Index, const Number*, bool,
              Index, Index* rows, Index* cols, Number* values) override {
    Index e = 0;
    if (values == nullptr) {
      const auto lower = [&](Index at, int n) {
        for (int j = 0; j < n; ++j)
          for (int i = j; i < n; ++i, ++e) {
            rows[e] = at + i;
            cols[e] = at + j;
          }
      };
      for (int k = 0; k < N_; ++k) {
        lower(uIndex(k), nu_);
        lower(xIndex(k + 1), nx_);
        if (k == 0) continue;
        for (int j = 0; j < nx_; ++j)
          for (int i = 0; i < nu_; ++i, ++e) {
            rows[e] = uIndex(k) + i;
            cols[e] = xIndex(k) + j;
          }
      }
      return true;
    }
    setPoint(w, new_x);
    if (!differentiate()) return false;
    const auto lower = [&](const Mat& h) {
      for (int j = 0; j < h.cols(); ++j)
        for (int i = j; i < h.rows(); ++i) values[e++] = obj_factor * h(i, j);
    };
    for (int k = 0; k < N_; ++k) {
      lower(data_.node(k).luu);
      lower(data_.node(k + 1).lxx);
      if (k == 0) continue;
      const Mat& lux = data_.node(k).lux;
      for (int j = 0; j < nx_; ++j)
        for (int i = 0; i < nu_; ++i) values[e++] = obj_factor * lux(i, j);
    }
    return true;
  }

  // Ipopt calls this at its starting point (iter 0) and after every
  // iteration; iteration i's record pairs its objective with the KKT error
  // of the iterate it started from, as the other solvers' traces do. In the
  // restoration phase the errors Ipopt reports are those of its feasibility
  // problem, not the OCP's (its inf_du reads ~1000 when a zero-tolerance run
  // goes on past machine precision), so the KKT error is unknown there: NaN.
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value,
                             Number inf_pr, Number inf_du, Number, Number, Number, Number, Number,
                             Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (error_) return false;
    if (iter > result_.iterations) tracker_.record(obj_value, kkt_error_);
    kkt_error_ = mode == Ipopt::RegularMode ? std::max(inf_pr, inf_du)
                                            : std::numeric_limits<double>::quiet_NaN();
    // Ipopt enforces max_iter and tol itself; only the wall clock is ours.
    wall_clock_stop_ = !tracker_.mayStart() && result_.status == SolveStatus::WallClock;
    return !wall_clock_stop_;
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* w, const Number* z_L,
                         const Number* z_U, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    final_us_.resize(N_);
    bound_multipliers_.resize(N_);
    for (int k = 0; k < N_; ++k) {
      final_us_[k] = Eigen::Map<const Vec>(w + uIndex(k), nu_);
      bound_multipliers_[k] =
          Eigen::Map<const Vec>(z_L + uIndex(k), nu_) - Eigen::Map<const Vec>(z_U + uIndex(k), nu_);
    }
  }

  // Ipopt's last iterate's controls and z_L - z_U of their bounds; empty
  // when Ipopt ended without one.
  const std::vector<Vec>& finalControls() const { return final_us_; }
  const std::vector<Vec>& boundMultipliers() const { return bound_multipliers_; }
  bool stoppedByWallClock() const { return wall_clock_stop_; }
  // The exception an OCP evaluation threw, if one did.
  std::exception_ptr error() const { return error_; }
  // max(inf_pr, inf_du) at the last iterate Ipopt reported (NaN if unknown).
  double kktError() const { return kkt_error_; }

 private:
  Index uIndex(int k) const { return k * block_; }
  Index xIndex(int k) const { return (k - 1) * block_ + nu_; }  // k >= 1
  Index pathRow(int k) const { return N_ * nx_ + (k - 1) * mc_; }  // node k >= 1's g

  void setPoint(const Number* w, bool new_x) {
    if (!new_x) return;
    for (int k = 0; k < N_; ++k) {
      us_[k] = Eigen::Map<const Vec>(w + uIndex(k), nu_);
      xs_[k + 1] = Eigen::Map<const Vec>(w + xIndex(k + 1), nx_);
    }
    evaluated_ = differentiated_ = false;
  }

  // cost_ and f_ at the point; false when either is not finite.
  bool evaluate() {
    if (!evaluated_) {
      Stopwatch clock;
      bool finite = true;
      values_finite_ = false;
      evaluated_ = true;
      if (!guarded([&] {
            cost_ = ocp_.terminalCost(data_, xs_[N_]);
            for (int k = 0; k < N_; ++k) {
              cost_ += ocp_.step(data_, k, xs_[k], us_[k], f_[k]);
              finite = finite && f_[k].allFinite();
            }
          }))
        return false;
      values_finite_ = finite && std::isfinite(cost_);
      result_.times.rollout_us += clock.us();
    }
    return values_finite_;
  }

  // The node derivatives at the point, read in place in data_ (ocp.step at the
  // same point rewrites only values calcDiff computed too); false when the
  // first derivatives are not finite.
  bool differentiate() {
    if (!differentiated_) {
      Stopwatch clock;
      derivatives_finite_ = false;
      differentiated_ = true;
      if (!guarded([&] { ocp_.calcDiff(data_, xs_, us_, gauss_newton_); })) return false;
      result_.times.derivatives_us += clock.us();
      bool finite = data_.node(N_).lx.allFinite();
      for (int k = 0; k < N_; ++k) {
        const NodeData& n = data_.node(k);
        finite = finite && n.lx.allFinite() && n.lu.allFinite() && n.dyn->fx.allFinite() &&
                 n.dyn->fu.allFinite();
      }
      derivatives_finite_ = finite;
    }
    return derivatives_finite_;
  }

  // Ipopt turns an exception from a callback into a plain failed solve; one
  // from the OCP (a MuJoCo error) is kept instead, stops Ipopt, and is
  // rethrown to the caller after OptimizeTNLP.
  template <class F>
  bool guarded(F&& f) {
    if (error_) return false;
    try {
      f();
      return true;
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  }

  const Ocp& ocp_;
  OcpData& data_;
  const Trajectory& start_;
  const bool gauss_newton_;
  BudgetTracker& tracker_;
  SolveResult& result_;
  const int N_, nx_, nu_, block_, mc_;
  std::vector<Vec> xs_, us_;  // the point; xs_[0] stays x0
  std::vector<Vec> f_;        // f(x_k, u_k) at the point
  double cost_ = 0;
  bool evaluated_ = false, values_finite_ = false;
  bool differentiated_ = false, derivatives_finite_ = false;
  double kkt_error_ = std::numeric_limits<double>::quiet_NaN();  // unknown before iter 0
  std::exception_ptr error_;
  bool wall_clock_stop_ = false;
  std::vector<Vec> final_us_, bound_multipliers_;
};

SolveStatus toSolveStatus(Ipopt::ApplicationReturnStatus s, bool wall_clock_stop) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
    // acceptable_tol is tol (see solve), so this too met the budget's tolerance.
    case Ipopt::Solved_To_Acceptable_Level:
      return SolveStatus::Converged;
    case Ipopt::Maximum_Iterations_Exceeded:
      return SolveStatus::MaxIterations;
    case Ipopt::User_Requested_Stop:
      return wall_clock_stop ? SolveStatus::WallClock : SolveStatus::Failed;
    case Ipopt::Diverging_Iterates:
    case Ipopt::Invalid_Number_Detected:
      return SolveStatus::Diverged;
    default:
      return SolveStatus::Failed;
  }
}

}  // namespace

IpoptSolver::IpoptSolver() = default;
IpoptSolver::~IpoptSolver() = default;

const FieldTable<IpoptSolver::Settings>& IpoptSolver::fields() {
  using S = Settings;
  static const auto table =
      FieldTable<S>()
          .choice("hessian", &S::gauss_newton, true,
                  {{"gauss-newton", true}, {"limited-memory", false}},
                  "the OCP's Gauss-Newton Hessian, or Ipopt's L-BFGS")
          .integer("verbosity", &S::verbosity, 0, 0, 12, "",
                   "Ipopt's print_level (0 prints nothing)");
  return table;
}

void IpoptSolver::setParameters(const nlohmann::json& params) {
  s_ = fields().read(params, "solver.params");
  app_.reset();
}

nlohmann::json IpoptSolver::parameters() const { return fields().write(s_); }

std::vector<ParameterPart> IpoptSolver::parameterDocs() const {
  return {{"ipopt", fields().docs()}};
}

const SolveResult& IpoptSolver::solve(const Ocp& ocp, Trajectory& trajectory,
                                      const Budget& budget) {
  OcpData& data = dataFor(ocp);
  SolveResult& result = result_;
  BudgetTracker tracker(budget, result);
  bound_multipliers_.clear();
  resizeControls(ocp, trajectory.us);
  trajectory.xs.resize(ocp.horizon() + 1);
  result.initial_cost = timedRollout(ocp, data, trajectory.us, trajectory.xs, result.times);

  if (!app_) {
    auto app = std::make_unique<Application>();
    app->ipopt = IpoptApplicationFactory();
    Ipopt::OptionsList& options = *app->ipopt->Options();
    options.SetIntegerValue("print_level", s_.verbosity);
    options.SetStringValue("sb", "yes");
    options.SetStringValue("hessian_approximation", s_.gauss_newton ? "exact" : "limited-memory");
    // "" reads no options file (Initialize() would read ./ipopt.opt).
    if (app->ipopt->Initialize("") != Ipopt::Solve_Succeeded)
      throw std::runtime_error("ipopt: the application failed to initialise");
    app_ = std::move(app);
  }
  Ipopt::OptionsList& options = *app_->ipopt->Options();
  options.SetIntegerValue("max_iter", std::max(budget.iterations, 0));
  // Ipopt needs tol > 0; a budget without a tolerance runs to max_iter.
  const double tol = std::max(budget.tolerance, std::numeric_limits<double>::min());
  options.SetNumericValue("tol", tol);
  // Ipopt also ends at "acceptable" points (1e-6 by default), after 15 of
  // them or when it stalls at one: not at the budget's tolerance unless the
  // two are the same.
  options.SetNumericValue("acceptable_tol", tol);

  auto* nlp = new OcpNlp(ocp, data, trajectory, s_.gauss_newton, tracker, result);
  const Ipopt::SmartPtr<Ipopt::TNLP> owner = nlp;
  const Ipopt::ApplicationReturnStatus ipopt_status = app_->ipopt->OptimizeTNLP(owner);
  if (nlp->error()) std::rethrow_exception(nlp->error());
  result.status = toSolveStatus(ipopt_status, nlp->stoppedByWallClock());

  // Ipopt's last iterate is the answer, also after a stall or a failed
  // restoration, unless it diverged or does not roll out.
  double cost = result.initial_cost;
  if (result.status != SolveStatus::Diverged && !nlp->finalControls().empty()) {
    std::vector<Vec> xs(trajectory.xs.size());
    const double rolled = timedRollout(ocp, data, nlp->finalControls(), xs, result.times);
    if (std::isfinite(rolled)) {
      trajectory.us = nlp->finalControls();
      bound_multipliers_ = nlp->boundMultipliers();
      trajectory.xs = std::move(xs);
      cost = rolled;
    } else {
      result.status = SolveStatus::Diverged;
    }
  }
  tracker.finish(cost, nlp->kktError());
  // Ipopt's own work: the KKT factorisations, line search and set-up.
  result.times.algebra_us = std::max(
      0.0, result.elapsed_us - result.times.derivatives_us - result.times.rollout_us);
  return result;
}

}  // namespace mpc
