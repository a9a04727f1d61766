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

#include "problems/model.h"

namespace mpc {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using VecRef = Eigen::Ref<const Eigen::VectorXd>;

// Per-node results and scratch. Allocated once by createData(); the calls
// below only write into it. x = (q, v): nx = 2 nv, nu = nv.
struct DynamicsData {
  explicit DynamicsData(int nv);
  virtual ~DynamicsData() = default;

  Vec x_next;             // f(x, u)
  Mat fx;                 // df/dx, nx x nx
  Mat fu;                 // df/du, nx x nu
  Eigen::Vector3d ee_pos; // end-effector site position at q (world frame)
  Matrix3X ee_jac;        // d ee_pos / dq, 3 x nv
  Vec gravity;            // g(q): the torque that holds the arm still
  Mat gravity_dq;         // dg/dq, nv x nv
};

class DynamicsProvider {
 public:
  virtual ~DynamicsProvider() = default;
  virtual std::string name() const = 0;
  virtual std::unique_ptr<DynamicsData> createData() const = 0;

  // x_next, ee_pos and gravity.
  virtual void calc(DynamicsData& data, const VecRef& x, const VecRef& u, double dt) const = 0;
  // Everything calc() writes, plus fx, fu, ee_jac and gravity_dq.
  virtual void calcDiff(DynamicsData& data, const VecRef& x, const VecRef& u,
                        double dt) const = 0;
  // ee_pos at q, and ee_jac when with_jacobian (the terminal node needs no more).
  virtual void kinematics(DynamicsData& data, const VecRef& q, bool with_jacobian) const = 0;

  const ArmModel& model() const { return *model_; }
  int nv() const { return model_->nv(); }

 protected:
  explicit DynamicsProvider(std::shared_ptr<const ArmModel> model) : model_(std::move(model)) {}
  std::shared_ptr<const ArmModel> model_;
};

// "analytic" or "mujoco-fd"; throws std::invalid_argument listing the valid names.
std::unique_ptr<DynamicsProvider> makeDynamicsProvider(const std::string& name,
                                                       std::shared_ptr<const ArmModel> model);
const char* const kDynamicsProviderNames[] = {"analytic", "mujoco-fd"};

}  // namespace mpc
