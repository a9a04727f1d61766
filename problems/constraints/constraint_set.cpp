#include "problems/constraints/constraint_set.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "problems/constraints/state_bounds.h"

namespace mpc {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}
}  // namespace

ConstraintSet::ConstraintSet(const ConstraintSettings& s, int nv) {
  const auto add = [&](std::unique_ptr<ConstraintResidual> r) {
    const int rows = r->dim();
    families_.push_back({std::move(r), dim_});
    dim_ += rows;
  };
  if (s.joint_lower_rad.size() > 0 || s.joint_upper_rad.size() > 0) {
    const char* key = "constraints.joint_position";
    require(s.joint_lower_rad.size() == nv && s.joint_upper_rad.size() == nv,
            std::string(key) + ": needs nv = " + std::to_string(nv) + " lower and upper bounds");
    require(s.joint_lower_rad.allFinite() && s.joint_upper_rad.allFinite(),
            std::string(key) + ": bounds must be finite");
    for (int i = 0; i < nv; ++i)
      require(s.joint_lower_rad[i] <= s.joint_upper_rad[i],
              std::string(key) + ": joint " + std::to_string(i) + " has lower > upper");
    add(StateBounds::jointPositions(s.joint_lower_rad, s.joint_upper_rad));
  }
  if (s.joint_velocity_rad_s.size() > 0) {
    const char* key = "constraints.joint_velocity";
    require(s.joint_velocity_rad_s.size() == nv,
            std::string(key) + ": needs nv = " + std::to_string(nv) + " limits");
    for (int i = 0; i < nv; ++i)
      require(std::isfinite(s.joint_velocity_rad_s[i]) && s.joint_velocity_rad_s[i] > 0,
              std::string(key) + ": limits must be finite and > 0");
    add(StateBounds::jointVelocities(s.joint_velocity_rad_s));
  }
  if (!s.ee_half_spaces.empty()) {
    for (size_t j = 0; j < s.ee_half_spaces.size(); ++j) {
      const HalfSpace& h = s.ee_half_spaces[j];
      require(h.normal.allFinite() && std::abs(h.normal.norm() - 1) <= 1e-9 &&
                  std::isfinite(h.offset_m),
              "constraints.ee_half_spaces[" + std::to_string(j) +
                  "]: needs a unit normal and a finite offset");
    }
    add(std::make_unique<EeHalfSpaces>(s.ee_half_spaces));
  }
}

void ConstraintSet::calc(const DynamicsData& d, const VecRef& x, VecOut g) const {
  for (const Family& f : families_) f.residual->calc(d, x, g.segment(f.row, f.residual->dim()));
}

void ConstraintSet::addJacobianTransposeTimes(const DynamicsData& d, const VecRef& x,
                                              const VecRef& w, VecOut lx) const {
  for (const Family& f : families_)
    f.residual->addJacobianTransposeTimes(d, x, w.segment(f.row, f.residual->dim()), lx);
}

void ConstraintSet::jacobian(const DynamicsData& d, const VecRef& x, MatOut gx) const {
  for (const Family& f : families_)
    f.residual->jacobian(d, x, gx.middleRows(f.row, f.residual->dim()));
}

double violation(const VecRef& g, int row, int n) {
  return n == 0 ? 0.0 : std::max(0.0, g.segment(row, n).maxCoeff());
}

}  // namespace mpc
