// The OCP's inequality constraints g(x_k) <= 0 as a list of families (the
// way Crocoddyl's constraint manager holds residuals), each switchable by the
// config (constraints.<family>, configs/README.md). They apply to the states
// x_1..x_N: x_0 is the measured state, which no control can change. Rows are
// the families' rows in the order joint_position, joint_velocity,
// ee_half_spaces, so a row of g means the same thing at every node.
#pragma once

#include <memory>
#include <vector>

#include "problems/constraints/constraint.h"
#include "problems/constraints/ee_half_spaces.h"

namespace mpc {

// Resolved settings (the config turns margins and defaults into these).
struct ConstraintSettings {
  Vec joint_lower_rad, joint_upper_rad;   // nv entries each; empty: joint_position off
  Vec joint_velocity_rad_s;               // nv entries; empty: joint_velocity off
  std::vector<HalfSpace> ee_half_spaces;  // empty: off
};

class ConstraintSet {
 public:
  struct Family {
    std::unique_ptr<ConstraintResidual> residual;
    int row;  // its first row in g
  };

  // Throws std::invalid_argument naming the setting (constraints.<family>)
  // on wrong sizes, non-finite values, lower > upper, a limit <= 0 or a
  // normal that is not a unit vector.
  ConstraintSet(const ConstraintSettings& settings, int nv);

  int dim() const { return dim_; }
  bool empty() const { return dim_ == 0; }
  const std::vector<Family>& families() const { return families_; }

  // g(x) into g (dim() entries); d holds ee_pos at x's q.
  void calc(const DynamicsData& d, const VecRef& x, VecOut g) const;
  // lx += (dg/dx)^T w (w: dim() entries); d holds ee_jac at x's q.
  void addJacobianTransposeTimes(const DynamicsData& d, const VecRef& x, const VecRef& w,
                                 VecOut lx) const;
  // dg/dx into gx (dim() x nx); d holds ee_jac at x's q.
  void jacobian(const DynamicsData& d, const VecRef& x, MatOut gx) const;

 private:
  std::vector<Family> families_;
  int dim_ = 0;
};

// max(0, max_i g_i) over rows [row, row + n) of g: how far a state is outside
// the family's set (0 inside it).
double violation(const VecRef& g, int row, int n);

}  // namespace mpc
