#include "problems/constraints/ee_half_spaces.h"

namespace mpc {

EeHalfSpaces::EeHalfSpaces(std::vector<HalfSpace> planes) : planes_(std::move(planes)) {}

void EeHalfSpaces::calc(const DynamicsData& d, const VecRef&, VecOut g) const {
  for (size_t j = 0; j < planes_.size(); ++j)
    g[j] = planes_[j].normal.dot(d.ee_pos) - planes_[j].offset_m;
}

// lx_q += ee_jac^T (sum_j w_j n_j): one 3-vector, one product.
void EeHalfSpaces::addJacobianTransposeTimes(const DynamicsData& d, const VecRef&, const VecRef& w,
                                             VecOut lx) const {
  Eigen::Vector3d pull = Eigen::Vector3d::Zero();
  for (size_t j = 0; j < planes_.size(); ++j) pull += w[j] * planes_[j].normal;
  lx.head(d.ee_jac.cols()).noalias() += d.ee_jac.transpose() * pull;
}

void EeHalfSpaces::jacobian(const DynamicsData& d, const VecRef&, MatOut gx) const {
  const int nv = static_cast<int>(d.ee_jac.cols());
  gx.setZero();
  for (size_t j = 0; j < planes_.size(); ++j)
    gx.row(j).head(nv).noalias() = planes_[j].normal.transpose() * d.ee_jac;
}

}  // namespace mpc
