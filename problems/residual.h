// A residual r(x, u) of one OCP node and its derivatives, computed from the
// node's state, control and DynamicsData cache (Crocoddyl's residual model):
// a cost term (problems/costs/cost.h) puts one under an activation and a
// weight, and a constraint family (problems/constraints/) is one with r = g
// for g(x, u) <= 0 (calc for g, jacobians() for g_x, g_u, addVjp for
// g_x^T lambda).
//
// The Jacobians are used in two forms. jacobians() writes them dense, for a
// caller that needs the matrices (tests, constraint solvers). The cost's hot
// paths use the products addVjp (R^T g) and addGaussNewton (R^T R) instead,
// which each residual writes for its structure (diagonal, or a frame's
// 3 x nv site Jacobian), so that no dense Jacobian is formed per iteration.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "problems/dynamics.h"

namespace mpc {

// Where one node's residuals are evaluated. u is empty at the terminal node.
struct NodePoint {
  const VecRef& x;
  const VecRef& u;
  const DynamicsData& dyn;
};

// One node's cost derivatives, summed over its terms. lg is the gradient in
// the "gravity residual" u - g(q): a term that depends on g(q) only through
// it writes its gradient there instead of into lu and lx; the OCP adds it to
// lu and its q-part -dg/dq^T lg to lx (from gravity_dq), or hands it to the
// provider's vjp as rho, so the adjoint gradient never forms dg/dq.
struct CostDerivatives {
  CostDerivatives(int nx, int nu);
  Vec lx, lu, lg;
  Mat lxx, luu, lux;  // Gauss-Newton; lux is nu x nx
};

// What a residual reads from DynamicsData besides x, u and its sites' frames.
enum Needs : unsigned {
  kNeedsGravity = 1u << 0,  // gravity, and gravity_dq for derivatives
  kNeedsControl = 1u << 1,  // u: the term has no terminal part
};

// A site whose frame a residual reads: pos (and jac for derivatives), and
// rot (and ang_jac) when rotation.
struct SiteRequest {
  int site;  // the model's site id
  bool rotation;
};

// One node's parameters of one residual (a target): part of the OCP's
// definition, which the task sets between solves and every solver's data
// reads. A residual with per-node parameters derives its own from this,
// declares them as `Params` and makes them in createParams; Ocp::termParams
// hands them out typed.
struct ResidualParams {
  virtual ~ResidualParams() = default;
};

// One node's scratch of one residual, in a solver's data (OcpData).
struct ResidualData {
  explicit ResidualData(int size) : r(Vec::Zero(size)) {}
  virtual ~ResidualData() = default;
  Vec r;
  // The DynamicsData frame of each of the residual's sites(), in their order
  // (Residual::addFrames).
  std::vector<int> frames;
  // The node's parameters in the model the data evaluates (null for a
  // residual without; Residual::createParams).
  const ResidualParams* params = nullptr;
};

// What a residual's factory may read besides its config entry: the model (the
// orientation term's default reference is the site's orientation at x_ref),
// the OCP's reference state, its node interval and the model's scales of the
// state and the torque (ocp.weights.state_w and torque_w, from the model's
// defaults; empty when it has none).
struct TermContext {
  const DynamicsProvider& dynamics;
  const Vec& x_ref;
  double dt_s;
  const Vec& state_w;
  const Vec& torque_w;
};

// Immutable, shared by every node and every OCP built from the same settings;
// what differs per node lives in its data.
class Residual {
 public:
  Residual(int size, unsigned needs, std::vector<SiteRequest> sites = {})
      : size_(size), needs_(needs), sites_(std::move(sites)) {}
  virtual ~Residual() = default;
  int size() const { return size_; }
  unsigned needs() const { return needs_; }
  const std::vector<SiteRequest>& sites() const { return sites_; }
  // Registers sites() as frames of dyn and returns their indices there, in
  // the order of sites() (what ResidualData::frames holds).
  std::vector<int> addFrames(DynamicsData& dyn) const {
    std::vector<int> frames;
    for (const SiteRequest& s : sites_) frames.push_back(dyn.addFrame(s.site, s.rotation));
    return frames;
  }
  // One node's parameters, null for a residual without.
  virtual std::unique_ptr<ResidualParams> createParams() const { return nullptr; }
  virtual std::unique_ptr<ResidualData> createData() const {
    return std::make_unique<ResidualData>(size_);
  }
  // The residual's own keys of its ocp.costs entry, resolved (the metrics
  // file's config echoes them).
  virtual nlohmann::json keys() const { return nlohmann::json::object(); }

  // d.r at p.
  virtual void calc(ResidualData& d, const NodePoint& p) const = 0;
  // dr/dx (size x nx) and dr/du (size x nu, zero columns at the terminal
  // node) at p, after calc at p with derivatives in p.dyn. rx and ru must
  // have their sizes.
  virtual void jacobians(ResidualData& d, const NodePoint& p, Mat& rx, Mat& ru) const = 0;
  // out += c (dr/dx, dr/du)^T g (a residual in u - g(q) writes into out.lg,
  // see CostDerivatives), after calc at p with derivatives in p.dyn.
  virtual void addVjp(ResidualData& d, const NodePoint& p, double c, const VecRef& g,
                      CostDerivatives& out) const = 0;
  // out += c R^T R in lxx, luu, lux (R = (dr/dx, dr/du), the Gauss-Newton
  // Hessian of c/2 |r|^2), after addVjp at p.
  virtual void addGaussNewton(ResidualData& d, const NodePoint& p, double c,
                              CostDerivatives& out) const = 0;

 private:
  int size_;
  unsigned needs_;
  std::vector<SiteRequest> sites_;
};

}  // namespace mpc
