// End-effector half-spaces n_j . p_ee(q) <= c_j (a wall, a table, a ceiling),
// any number of them: g_j = n_j . p_ee - c_j, dg_j/dq = n_j^T ee_jac
// (constraints.ee_half_spaces, configs/README.md). The normals are unit
// vectors (the config is checked, not normalised), so g_j is the signed
// distance to plane j in metres.
#pragma once

#include <vector>

#include "problems/constraints/constraint.h"

namespace mpc {

struct HalfSpace {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, pointing out of the allowed side
  double offset_m = 0;     // c: the plane is n . p = c
};

class EeHalfSpaces : public ConstraintResidual {
 public:
  explicit EeHalfSpaces(std::vector<HalfSpace> planes);
  const char* name() const override { return "ee_half_spaces"; }
  int dim() const override { return static_cast<int>(planes_.size()); }
  void calc(const DynamicsData& d, const VecRef& x, VecOut g) const override;
  void addJacobianTransposeTimes(const DynamicsData& d, const VecRef& x, const VecRef& w,
                                 VecOut lx) const override;
  void jacobian(const DynamicsData& d, const VecRef& x, MatOut gx) const override;

 private:
  std::vector<HalfSpace> planes_;
};

}  // namespace mpc
