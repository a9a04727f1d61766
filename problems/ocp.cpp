#include "problems/ocp.h"

#include <atomic>
#include <cmath>
#include <stdexcept>

#include "problems/ocp_data.h"


namespace mpc {

NodeData::NodeData(std::unique_ptr<DynamicsData> dynamics, TermData terms, int nx, int nu)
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

std::uint64_t nextOcpId() {
  static std::atomic<std::uint64_t> next{0};
  return ++next;
}
}  // namespace

Ocp::Ocp(std::shared_ptr<const DynamicsProvider> dynamics, OcpSettings settings)
    : dynamics_(std::move(dynamics)),
      settings_(resolved(std::move(settings), *dynamics_)),
      nv_(dynamics_->nv()),
      costs_(settings_.costs),
      constraints_(settings_.constraints, nv_),
      frames_(dynamics_->createData()),
      id_(nextOcpId()) {
  x0_ = settings_.x_ref;
  for (int i = 0; i < costs_.size(); ++i)
    term_frames_.push_back(costs_[i].residual().addFrames(*frames_));
  family_frames_ = constraints_.addFrames(*frames_);
  for (int f = 0; f < frames_->frameCount(); ++f) frames_->setRotation(f, false);
  const int N = horizon();
  nodes_.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    static_cast<NodeTerms&>(nodes_[k]) = costs_.createTerms(k == N);
    updateRotations(nodes_[k]);
  }
}

OcpData::OcpData(const Ocp& ocp)
    : ocp_id_(ocp.id_),
      revision_(ocp.revision_),
      derivatives_revision_(ocp.revision_),
      scratch_(ocp.createDynamicsData()),
      constraints_(ocp.constraints_.createData(ocp.family_frames_)),
      lambda_(ocp.nx()),
      lambda_next_(ocp.nx()) {
  nodes_.reserve(ocp.horizon() + 1);
  for (const Ocp::Node& m : ocp.nodes_) {
    NodeData& n = nodes_.emplace_back(
        ocp.createDynamicsData(), ocp.costs_.createData(m, ocp.term_frames_), ocp.nx(), ocp.nu());
    for (int f = 0; f < n.dyn->frameCount(); ++f) n.dyn->setRotation(f, m.rotations[f]);
  }
}

std::unique_ptr<OcpData> Ocp::createData() const { return std::make_unique<OcpData>(*this); }

OcpData& Ocp::data(std::unique_ptr<OcpData>& slot) const {
  if (!slot || slot->ocp_id_ != id_) slot = createData();
  return *slot;
}

void Ocp::sync(OcpData& d) const {
  if (d.ocp_id_ != id_) throw std::logic_error("an OcpData of another Ocp");
  if (d.revision_ == revision_) return;
  for (size_t k = 0; k < nodes_.size(); ++k) {
    DynamicsData& dyn = *d.nodes_[k].dyn;
    for (int f = 0; f < dyn.frameCount(); ++f) dyn.setRotation(f, nodes_[k].rotations[f]);
  }
  d.revision_ = revision_;
}

std::unique_ptr<DynamicsData> Ocp::createDynamicsData() const {
  std::unique_ptr<DynamicsData> d = dynamics_->createData();
  for (int f = 0; f < frames_->frameCount(); ++f) d->addFrame(frames_->frame(f).site, false);
  return d;
}

void Ocp::requireNode(int node) const {
  require(node >= 0 && node <= horizon(), "cost term node out of range");
}

void Ocp::updateRotations(Node& m) const {
  // Whether a residual whose frames are these reads frame f's rotation.
  const auto reads = [](const Residual& r, const std::vector<int>& frames, int f) {
    for (size_t j = 0; j < r.sites().size(); ++j)
      if (r.sites()[j].rotation && frames[j] == f) return true;
    return false;
  };
  m.rotations.assign(frames_->frameCount(), false);
  for (int f = 0; f < frames_->frameCount(); ++f) {
    bool rotation = false;
    for (int i = 0; i < costs_.size(); ++i)
      rotation = rotation || (m.weights[i] > 0 && reads(costs_[i].residual(), term_frames_[i], f));
    const auto& families = constraints_.families();
    for (size_t i = 0; i < families.size(); ++i)
      rotation = rotation || reads(*families[i].residual, family_frames_[i], f);
    m.rotations[f] = rotation;
  }
}

void Ocp::setInitialState(const VecRef& x0) {
  if (x0.size() != nx())
    throw std::invalid_argument("initial state needs nx = " + std::to_string(nx()) + " entries");
  require(x0.allFinite(), "initial state is not finite");
  x0_ = x0;
  ++revision_;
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
  Node& m = nodes_[node];
  m.weights[term.index] = weight;
  updateRotations(m);
  ++revision_;
}

double Ocp::step(OcpData& d, int k, const VecRef& x, const VecRef& u, Vec& x_next) const {
  sync(d);
  NodeData& n = d.nodes_[k];
  dynamics_->calc(*n.dyn, x, u, dt());
  x_next = n.dyn->x_next;
  return dt() * costs_.value(nodes_[k], n.costs, {x, u, *n.dyn}, nullptr);
}

double Ocp::terminalCost(OcpData& d, const VecRef& x) const {
  sync(d);
  NodeData& n = d.nodes_[horizon()];
  dynamics_->kinematics(*n.dyn, x.head(nv_), false);
  const VecRef no_u = x.head(0);
  return costs_.value(nodes_[horizon()], n.costs, {x, no_u, *n.dyn}, nullptr);
}

double Ocp::rollout(OcpData& d, const std::vector<Vec>& us, std::vector<Vec>& xs) const {
  const int N = horizon();
  xs[0] = x0_;
  double cost = 0;
  for (int k = 0; k < N; ++k) cost += step(d, k, xs[k], us[k], xs[k + 1]);
  return cost + terminalCost(d, xs[N]);
}

namespace {
void clearGradient(CostDerivatives& n) {
  n.lx.setZero();
  n.lu.setZero();
  n.lg.setZero();
}
}  // namespace

void Ocp::costDerivatives(const Node& m, NodeData& n, const VecRef& x, const VecRef& u,
                          bool terminal, bool hessians) const {
  const NodePoint p{x, u, *n.dyn};
  const double scale = terminal ? 1.0 : dt();
  clearGradient(n);
  costs_.addGradient(m, n.costs, p, scale, n, TermSet::All);
  if (!terminal) {
    // The gravity channel: r = u - g(q) has dr/du = 1 and dr/dq = -dg/dq.
    n.lu += n.lg;
    n.lx.head(nv_).noalias() -= n.dyn->gravity_dq.transpose() * n.lg;
  }
  if (hessians) costs_.gaussNewton(m, n.costs, p, scale, n);
}

void Ocp::calcDiff(OcpData& d, const std::vector<Vec>& xs, const std::vector<Vec>& us,
                   bool hessians) const {
  sync(d);
  const int N = horizon();
  for (int k = 0; k < N; ++k) {
    dynamics_->calcDiff(*d.nodes_[k].dyn, xs[k], us[k], dt());
    costDerivatives(nodes_[k], d.nodes_[k], xs[k], us[k], false, hessians);
  }
  dynamics_->kinematics(*d.nodes_[N].dyn, xs[N].head(nv_), true);
  costDerivatives(nodes_[N], d.nodes_[N], xs[N], xs[N].head(0), true, hessians);
  d.derivatives_revision_ = revision_;
  d.derivatives_current_ = true;
}

void Ocp::requireCurrentDerivatives(const OcpData& d, const char* what) const {
  if (d.ocp_id_ != id_) throw std::logic_error("an OcpData of another Ocp");
  if (!d.derivatives_current_ || d.derivatives_revision_ != revision_) throw std::logic_error(what);
}

void Ocp::costDerivatives(OcpData& d, int k, const VecRef& x, const VecRef& u,
                          bool hessians) const {
  requireCurrentDerivatives(d, "Ocp::costDerivatives needs calcDiff after the last change");
  costDerivatives(nodes_[k], d.nodes_[k], x, u, k == horizon(), hessians);
}

void Ocp::gradientOverCalcDiff(OcpData& d, std::vector<Vec>& grad, const std::vector<Vec>& xs,
                               ObjectiveExtension* extension) const {
  requireCurrentDerivatives(
      d, "Ocp::gradientOverCalcDiff needs calcDiff after the last change of x0 or targets");
  const int N = horizon();
  Vec& lambda = d.lambda_;
  Vec& lambda_next = d.lambda_next_;
  lambda_next = d.nodes_[N].lx;
  if (extension) extension->addStateGradient(N, *d.nodes_[N].dyn, xs[N], lambda_next);
  for (int k = N - 1; k >= 0; --k) {
    const NodeData& n = d.nodes_[k];
    grad[k] = n.lu;
    grad[k].noalias() += n.dyn->fu.transpose() * lambda_next;
    lambda = n.lx;
    if (extension && k > 0) extension->addStateGradient(k, *n.dyn, xs[k], lambda);
    lambda.noalias() += n.dyn->fx.transpose() * lambda_next;
    lambda.swap(lambda_next);
  }
}

double Ocp::gradient(OcpData& d, const std::vector<Vec>& xs, const std::vector<Vec>& us,
                     std::vector<Vec>& grad, ObjectiveExtension* extension) const {
  sync(d);
  const int N = horizon();
  d.derivatives_current_ = false;
  Vec& lambda = d.lambda_;
  Vec& lambda_next = d.lambda_next_;
  NodeData& last = d.nodes_[N];
  dynamics_->kinematics(*last.dyn, xs[N].head(nv_), true);
  const VecRef no_u = xs[N].head(0);
  clearGradient(last);
  costs_.addGradient(nodes_[N], last.costs, {xs[N], no_u, *last.dyn}, 1.0, last, TermSet::All);
  if (extension) extension->addStateGradient(N, *last.dyn, xs[N], last.lx);
  lambda_next = last.lx;
  double squared = 0;
  for (int k = N - 1; k >= 0; --k) {
    NodeData& n = d.nodes_[k];
    const Node& m = nodes_[k];
    const VecRef x = xs[k], u = us[k];
    const NodePoint p{x, u, *n.dyn};
    // rho = lg needs g(q) before the products; they leave the frames' Jacobians
    // that the other terms need.
    dynamics_->ensureCalc(*n.dyn, x, u, dt());
    clearGradient(n);
    costs_.addGradient(m, n.costs, p, dt(), n, TermSet::WithoutSiteJacobians);
    dynamics_->vjp(*n.dyn, x, u, dt(), lambda_next, n.lg, lambda, grad[k]);
    costs_.addGradient(m, n.costs, p, dt(), n, TermSet::SiteJacobiansOnly);
    n.lu += n.lg;
    if (extension && k > 0) extension->addStateGradient(k, *n.dyn, x, n.lx);
    grad[k] += n.lu;
    lambda += n.lx;
    lambda.swap(lambda_next);
    squared += grad[k].squaredNorm();
  }
  return std::sqrt(squared);
}

// On node 0's terms with a dynamics cache of its own: the residuals' data
// there is overwritten, which every pass recomputes before it reads.
TermValues Ocp::runningTerms(OcpData& d, const VecRef& x, const VecRef& u) const {
  sync(d);
  DynamicsData& scratch = *d.scratch_;
  for (int f = 0; f < scratch.frameCount(); ++f) scratch.setRotation(f, nodes_[0].rotations[f]);
  dynamics_->calc(scratch, x, u, dt());
  TermValues terms;
  costs_.value(nodes_[0], d.nodes_[0].costs, {x, u, scratch}, &terms);
  return terms;
}

Vec Ocp::gravity(OcpData& d, const VecRef& q) const {
  sync(d);
  Vec x = Vec::Zero(nx());
  x.head(nv_) = q;
  dynamics_->calc(*d.scratch_, x, Vec::Zero(nu()), dt());
  return d.scratch_->gravity;
}

}  // namespace mpc
