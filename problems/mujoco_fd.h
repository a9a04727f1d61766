// The reference provider: every value comes from MuJoCo (mj_forward with the
// constraint solver disabled, mj_rne for g(q), mj_jacSite), integrated here by
// semi-implicit Euler; fx, fu and dg/dq are finite differences of that. The
// torque enters as qfrc_applied, so controls are not clamped to ctrlrange and
// the function is the same one the analytic provider differentiates exactly.
#pragma once

#include "problems/dynamics.h"

namespace mpc {

class MujocoFdDynamics : public DynamicsProvider {
 public:
  // centered: central differences (accurate, 2x the cost); otherwise forward
  // differences, as mjd_transitionFD does by default.
  explicit MujocoFdDynamics(std::shared_ptr<const ArmModel> model, bool centered = false);

  std::string name() const override { return "mujoco-fd"; }
  std::unique_ptr<DynamicsData> createData() const override;
  void calc(DynamicsData& data, const VecRef& x, const VecRef& u, double dt) const override;
  void calcDiff(DynamicsData& data, const VecRef& x, const VecRef& u, double dt) const override;
  void kinematics(DynamicsData& data, const VecRef& q, bool with_jacobian) const override;

 private:
  struct Data;
  void step(Data& d, const VecRef& x, const VecRef& u, double dt, Vec& x_next) const;
  void gravity(Data& d, const VecRef& q, Vec& g) const;

  MjModelPtr free_space_;  // the arm's model with constraints disabled
  bool centered_;
};

}  // namespace mpc
