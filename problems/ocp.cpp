#include "problems/ocp.h"

#include <cmath>
#include <stdexcept>


namespace mpc {

NodeData::NodeData(std::unique_ptr<DynamicsData> dynamics, std::vector<CostData> terms, int nx,
                   int nu)
    : CostDerivatives(nx, nu), dyn(std::move(dynamics)), costs(std::move(terms)) {}

namespace {
// Takes the message as a C string: building a std::string per call would
// allocate on every control cycle (setInitialState, setWeight).
void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

// The settings with every default filled in, checked against the model.
OcpSettings resolved(OcpSettings s, const DynamicsProvider& dynamics) {
  const int n = dynamics.nv();
  require(s.horizon >= 1, "ocp.horizon must be >= 1");
  require(s.dt_s > 0, "ocp.dt_s must be > 0");
  if (s.x_ref.size() == 0) {
    require(n == 7, "ocp.x_ref has no default for a model with nv != 7");
    s.x_ref = Vec::Zero(14);
    s.x_ref.head(7) = paperInitialConfiguration();
  }
  require(s.x_ref.size() == 2 * n, "ocp.x_ref needs nx entries");
  checkControlBounds(s.control_bounds, n);
  if (s.costs.empty()) {
    const Vec none;
    s.costs = paperTerms(CostWeights{}, {dynamics, s.x_ref, s.dt_s, none, none});
  }
  return s;
}
}  // namespace

Ocp::Ocp(std::shared_ptr<const DynamicsProvider> dynamics, OcpSettings settings)
    : dynamics_(std::move(dynamics)),
      settings_(resolved(std::move(settings), *dynamics_)),
      nv_(dynamics_->nv()),
      costs_(settings_.costs),
      constraints_(settings_.constraints, nv_),
      lambda_(2 * nv_),
      lambda_next_(2 * nv_) {
  x0_ = settings_.x_ref;
  const int N = horizon();
  nodes_.reserve(N + 1);
  // Every node registers the same frames in the same order: the families'
  // scratch, shared by the nodes, records one index per site for all.
  for (int k = 0; k <= N; ++k) {
    NodeData& n =
        nodes_.emplace_back(dynamics_->createData(), costs_.createData(k == N), nx(), nu());
    for (int i = 0; i < costs_.size(); ++i)
      costs_[i].residual().addFrames(*n.costs[i].residual, *n.dyn);
    constraints_.addFrames(*n.dyn);
    updateRotations(n);
  }
  scratch_ = createData();
}

std::unique_ptr<DynamicsData> Ocp::createData() const {
  std::unique_ptr<DynamicsData> d = dynamics_->createData();
  const DynamicsData& first = *nodes_[0].dyn;
  for (int f = 0; f < first.frameCount(); ++f) d->addFrame(first.frame(f).site, false);
  return d;
}

void Ocp::requireNode(int node) const {
  require(node >= 0 && node <= horizon(), "cost term node out of range");
}

void Ocp::updateRotations(NodeData& n) const {
  // Whether r, evaluated with d, reads frame f's rotation.
  const auto reads = [](const Residual& r, const ResidualData& d, int f) {
    for (size_t j = 0; j < r.sites().size(); ++j)
      if (r.sites()[j].rotation && d.frames[j] == f) return true;
    return false;
  };
  DynamicsData& dyn = *n.dyn;
  for (int f = 0; f < dyn.frameCount(); ++f) {
    bool rotation = false;
    for (int i = 0; i < costs_.size(); ++i) {
      const CostData& term = n.costs[i];
      rotation = rotation || (term.weight > 0 && reads(costs_[i].residual(), *term.residual, f));
    }
    for (const ConstraintSet::Family& c : constraints_.families())
      rotation = rotation || reads(*c.residual, *c.scratch->data, f);
    dyn.setRotation(f, rotation);
  }
}

void Ocp::setInitialState(const VecRef& x0) {
  if (x0.size() != nx())
    throw std::invalid_argument("initial state needs nx = " + std::to_string(nx()) + " entries");
  require(x0.allFinite(), "initial state is not finite");
  x0_ = x0;
  derivatives_current_ = false;
}

std::optional<TermId> Ocp::term(std::string_view name) const {
  const int i = costs_.index(name);
  if (i < 0) return std::nullopt;
  return TermId{i};
}

void Ocp::setWeight(TermId term, int node, double weight) {
  requireNode(node);
  require(term.index >= 0 && term.index < costs_.size(), "cost term out of range");
  require(std::isfinite(weight) && weight >= 0, "cost term weights must be finite and >= 0");
  require(node < horizon() || weight == 0 || costs_[term.index].hasTerminal(),
          "a term without a terminal part has weight 0 at the terminal node");
  NodeData& n = nodes_[node];
  n.costs[term.index].weight = weight;
  updateRotations(n);
  derivatives_current_ = false;
}

double Ocp::step(int k, const VecRef& x, const VecRef& u, Vec& x_next) {
  NodeData& n = nodes_[k];
  dynamics_->calc(*n.dyn, x, u, dt());
  x_next = n.dyn->x_next;
  return dt() * costs_.value(n.costs, {x, u, *n.dyn}, nullptr);
}

double Ocp::terminalCost(const VecRef& x) {
  NodeData& n = nodes_[horizon()];
  dynamics_->kinematics(*n.dyn, x.head(nv_), false);
  const VecRef no_u = x.head(0);
  return costs_.value(n.costs, {x, no_u, *n.dyn}, nullptr);
}

double Ocp::rollout(const std::vector<Vec>& us, std::vector<Vec>& xs) {
  const int N = horizon();
  xs[0] = x0_;
  double cost = 0;
  for (int k = 0; k < N; ++k) cost += step(k, xs[k], us[k], xs[k + 1]);
  return cost + terminalCost(xs[N]);
}

namespace {
void clearGradient(CostDerivatives& n) {
  n.lx.setZero();
  n.lu.setZero();
  n.lg.setZero();
}
}  // namespace

void Ocp::costDerivatives(NodeData& n, const VecRef& x, const VecRef& u, bool terminal,
                          bool hessians) const {
  const NodePoint p{x, u, *n.dyn};
  const double scale = terminal ? 1.0 : dt();
  clearGradient(n);
  costs_.addGradient(n.costs, p, scale, n, TermSet::All);
  if (!terminal) {
    // The gravity channel: r = u - g(q) has dr/du = 1 and dr/dq = -dg/dq.
    n.lu += n.lg;
    n.lx.head(nv_).noalias() -= n.dyn->gravity_dq.transpose() * n.lg;
  }
  if (hessians) costs_.gaussNewton(n.costs, p, scale, n);
}

void Ocp::calcDiff(const std::vector<Vec>& xs, const std::vector<Vec>& us, bool hessians) {
  const int N = horizon();
  for (int k = 0; k < N; ++k) {
    dynamics_->calcDiff(*nodes_[k].dyn, xs[k], us[k], dt());
    costDerivatives(nodes_[k], xs[k], us[k], false, hessians);
  }
  dynamics_->kinematics(*nodes_[N].dyn, xs[N].head(nv_), true);
  costDerivatives(nodes_[N], xs[N], xs[N].head(0), true, hessians);
  derivatives_current_ = true;
}

void Ocp::costDerivatives(int k, const VecRef& x, const VecRef& u, bool hessians) {
  if (!derivatives_current_)
    throw std::logic_error("Ocp::costDerivatives needs calcDiff after the last change");
  costDerivatives(nodes_[k], x, u, k == horizon(), hessians);
}

void Ocp::gradientOverCalcDiff(std::vector<Vec>& grad, const std::vector<Vec>& xs,
                               const ObjectiveExtension* extension) {
  if (!derivatives_current_)
    throw std::logic_error(
        "Ocp::gradientOverCalcDiff needs calcDiff after the last change of x0 or targets");
  const int N = horizon();
  lambda_next_ = nodes_[N].lx;
  if (extension) extension->addStateGradient(N, *nodes_[N].dyn, xs[N], lambda_next_);
  for (int k = N - 1; k >= 0; --k) {
    const NodeData& n = nodes_[k];
    grad[k] = n.lu;
    grad[k].noalias() += n.dyn->fu.transpose() * lambda_next_;
    lambda_ = n.lx;
    if (extension && k > 0) extension->addStateGradient(k, *n.dyn, xs[k], lambda_);
    lambda_.noalias() += n.dyn->fx.transpose() * lambda_next_;
    lambda_.swap(lambda_next_);
  }
}

double Ocp::gradient(const std::vector<Vec>& xs, const std::vector<Vec>& us, std::vector<Vec>& grad,
                     const ObjectiveExtension* extension) {
  const int N = horizon();
  derivatives_current_ = false;
  NodeData& last = nodes_[N];
  dynamics_->kinematics(*last.dyn, xs[N].head(nv_), true);
  const VecRef no_u = xs[N].head(0);
  clearGradient(last);
  costs_.addGradient(last.costs, {xs[N], no_u, *last.dyn}, 1.0, last, TermSet::All);
  if (extension) extension->addStateGradient(N, *last.dyn, xs[N], last.lx);
  lambda_next_ = last.lx;
  double squared = 0;
  for (int k = N - 1; k >= 0; --k) {
    NodeData& n = nodes_[k];
    const VecRef x = xs[k], u = us[k];
    const NodePoint p{x, u, *n.dyn};
    // rho = lg needs g(q) before the products; they leave the frames' Jacobians
    // that the other terms need.
    dynamics_->ensureCalc(*n.dyn, x, u, dt());
    clearGradient(n);
    costs_.addGradient(n.costs, p, dt(), n, TermSet::WithoutSiteJacobians);
    dynamics_->vjp(*n.dyn, x, u, dt(), lambda_next_, n.lg, lambda_, grad[k]);
    costs_.addGradient(n.costs, p, dt(), n, TermSet::SiteJacobiansOnly);
    n.lu += n.lg;
    if (extension && k > 0) extension->addStateGradient(k, *n.dyn, x, n.lx);
    grad[k] += n.lu;
    lambda_ += n.lx;
    lambda_.swap(lambda_next_);
    squared += grad[k].squaredNorm();
  }
  return std::sqrt(squared);
}

// On node 0's term data with a dynamics cache of its own: the residuals'
// scratch there is overwritten, which every pass recomputes before it reads.
TermValues Ocp::runningTerms(const VecRef& x, const VecRef& u) {
  NodeData& first = nodes_[0];
  for (int f = 0; f < scratch_->frameCount(); ++f)
    scratch_->setRotation(f, first.dyn->frame(f).rotation);
  dynamics_->calc(*scratch_, x, u, dt());
  TermValues terms;
  costs_.value(first.costs, {x, u, *scratch_}, &terms);
  return terms;
}

Vec Ocp::gravity(const VecRef& q) {
  Vec x = Vec::Zero(nx());
  x.head(nv_) = q;
  dynamics_->calc(*scratch_, x, Vec::Zero(nu()), dt());
  return scratch_->gravity;
}

}  // namespace mpc
