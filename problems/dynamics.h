// What one OCP node needs from the arm's dynamics, behind one interface with
// two providers: "analytic" (rigid-body algorithms and exact derivatives
// written here) and "mujoco-fd" (MuJoCo's forward dynamics, finite
// differences). Both describe the same function of (x, u):
//   a = M(q)^-1 (u - b(q, v) - D v)   (free space: no contacts, no limits)
//   v' = v + dt a,  q' = q + dt v'     (semi-implicit Euler)
// with M including the joints' armature and D their damping.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "problems/model.h"
#include "problems/registry.h"

namespace mpc {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using VecRef = Eigen::Ref<const Eigen::VectorXd>;

// A site's pose at q and its Jacobians, for the residuals that read the site.
struct Frame {
  int site;              // the model's site id
  bool rotation;         // rot and ang_jac are computed too
  Eigen::Vector3d pos;   // world frame
  Matrix3X jac;          // d pos / dq, 3 x nv
  Eigen::Matrix3d rot;   // world from site, with pos
  Matrix3X ang_jac;      // its world-frame angular velocity Jacobian, 3 x nv, with jac
};

// Per-node results and scratch. Allocated once by createData() and
// addFrame(); the calls below only write into it. x = (q, v): nx = 2 nv, nu = nv.
struct DynamicsData {
  explicit DynamicsData(int nv);
  virtual ~DynamicsData() = default;

  // The index of the site's frame, added unless there is one; asking for the
  // rotation turns it on. The list only grows, so an index stays valid.
  int addFrame(int site, bool rotation);
  // Whether a frame's rotation is computed: a node computes it only where a
  // term on there reads it, so that the default cost does not pay for it.
  void setRotation(int index, bool rotation);
  int frameCount() const { return static_cast<int>(frames_.size()); }
  const Frame& frame(int index) const { return frames_[index]; }
  // For the providers, which write pos, jac, rot and ang_jac.
  Frame& frame(int index) { return frames_[index]; }
  // Changes with the list and the rotation flags, for a provider that reuses
  // what it computed (analytic).
  unsigned framesVersion() const { return frames_version_; }

  Vec x_next;             // f(x, u)
  Mat fx;                 // df/dx, nx x nx
  Mat fu;                 // df/du, nx x nu
  Vec gravity;            // g(q): the torque that holds the arm still
  Mat gravity_dq;         // dg/dq, nv x nv

 private:
  std::vector<Frame> frames_;
  unsigned frames_version_ = 0;
};

class DynamicsProvider {
 public:
  virtual ~DynamicsProvider() = default;
  virtual std::string name() const = 0;
  virtual std::unique_ptr<DynamicsData> createData() const = 0;

  // x_next, every frame's pos and gravity. Here and below, a frame's rot
  // comes with its pos and its ang_jac with its jac where its rotation is on.
  virtual void calc(DynamicsData& data, const VecRef& x, const VecRef& u, double dt) const = 0;
  // Everything calc() writes, plus fx, fu, the frames' jac and gravity_dq.
  virtual void calcDiff(DynamicsData& data, const VecRef& x, const VecRef& u,
                        double dt) const = 0;
  // The frames' pos at q, and jac when with_jacobian (the terminal node needs no more).
  virtual void kinematics(DynamicsData& data, const VecRef& q, bool with_jacobian) const = 0;

  // What calc() leaves, at (x, u, dt). A provider that records the arguments
  // its data was last computed at (analytic) does no work when they are
  // exactly these, as after a rollout through the same data; the default
  // always calls calc().
  virtual void ensureCalc(DynamicsData& data, const VecRef& x, const VecRef& u, double dt) const;
  // The vector-Jacobian products of one step, for an adjoint pass that never
  // forms fx, fu or dg/dq:
  //   out_x = fx^T lambda - [ (dg/dq)^T rho ; 0 ],   out_u = fu^T lambda,
  // at (x, u, dt); lambda (nx) is the adjoint of x_next, rho (nu) the gradient
  // of a cost in the residual u - g(q), whose q-derivative thus enters out_x
  // (the OCP's torque term: rho = its lu). out_x and out_u get sizes nx and nu
  // (no allocation when they have them) and must not alias lambda or rho.
  // Leaves in data what calc() leaves plus the frames' jac, at (x, u, dt); fx, fu
  // and gravity_dq are unspecified after it. Calling calc() first is never
  // required: a provider that records its arguments (analytic) reuses the
  // values of a calc(), ensureCalc() or vjp() on data at exactly (x, u, dt)
  // and recomputes them otherwise. The default: calcDiff() and the products
  // (mujoco-fd uses it).
  virtual void vjp(DynamicsData& data, const VecRef& x, const VecRef& u, double dt,
                   const VecRef& lambda, const VecRef& rho, Vec& out_x, Vec& out_u) const;

  const ArmModel& model() const { return *model_; }
  int nv() const { return model_->nv(); }

 protected:
  explicit DynamicsProvider(std::shared_ptr<const ArmModel> model) : model_(std::move(model)) {}
  std::shared_ptr<const ArmModel> model_;
};

// One line of problems/dynamics.cpp's table.
struct DynamicsProviderType {
  const char* name;  // the config's `provider`
  std::unique_ptr<DynamicsProvider> (*make)(std::shared_ptr<const ArmModel> model);
};

// "analytic" and "mujoco-fd".
const Registry<DynamicsProviderType>& dynamicsProviders();

// dynamicsProviders().at(name).make(model): throws std::invalid_argument
// listing the valid names.
std::unique_ptr<DynamicsProvider> makeDynamicsProvider(const std::string& name,
                                                       std::shared_ptr<const ArmModel> model);

}  // namespace mpc
