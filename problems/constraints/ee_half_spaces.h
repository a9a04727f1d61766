// Half-spaces n_j . p_j(q) <= c_j for sites of the arm (a wall, a table, a
// ceiling), any number of them, p_j the position of plane j's site (default
// the config's ee_site): g_j = n_j . p_j - c_j, dg_j/dq = n_j^T J_j, J_j the
// site's Jacobian (the ee_half_spaces family, configs/README.md). The
// normals are unit vectors within 1e-6 (checked, then normalised exactly, so
// that a typo is not silently rescaled), so g_j is the signed distance to
// plane j in metres.
#pragma once

#include <vector>

#include "problems/keys.h"
#include "problems/params.h"
#include "problems/residual.h"

namespace mpc {

struct HalfSpace {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, pointing out of the allowed side
  double offset_m = 0;     // c: the plane is n . p = c
  keys::Site site;         // the point kept on the allowed side
};

class EeHalfSpaces : public Residual {
 public:
  // Throws std::invalid_argument naming key[j].normal or .offset_m (key: where
  // the planes were read) on a normal that is not a unit vector or a
  // non-finite offset.
  explicit EeHalfSpaces(std::vector<HalfSpace> planes,
                        const std::string& key = "constraints.ee_half_spaces");
  nlohmann::json keys() const override;
  void calc(ResidualData& d, const NodePoint& p) const override;
  void jacobians(ResidualData& d, const NodePoint& p, Mat& rx, Mat& ru) const override;
  void addVjp(ResidualData& d, const NodePoint& p, double c, const VecRef& g,
              CostDerivatives& out) const override;
  void addGaussNewton(ResidualData& d, const NodePoint& p, double c,
                      CostDerivatives& out) const override;

 private:
  std::vector<HalfSpace> planes_;
  std::vector<size_t> site_of_;  // per plane, its site's index in sites()
};

// The planes, a non-empty array of {normal, offset_m, site} at key.
std::shared_ptr<const Residual> parseHalfSpaces(const nlohmann::json& planes,
                                                const std::string& key, const ArmModel& arm);
// The family's entry {planes}; null when off.
std::shared_ptr<const Residual> parseHalfSpaces(Params& entry, const ArmModel& arm, bool enabled);

}  // namespace mpc
