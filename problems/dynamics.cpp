#include "problems/dynamics.h"

#include "problems/analytic.h"
#include "problems/mujoco_fd.h"

namespace mpc {

DynamicsData::DynamicsData(int nv)
    : x_next(Vec::Zero(2 * nv)),
      fx(Mat::Zero(2 * nv, 2 * nv)),
      fu(Mat::Zero(2 * nv, nv)),
      gravity(Vec::Zero(nv)),
      gravity_dq(Mat::Zero(nv, nv)) {}

int DynamicsData::addFrame(int site, bool rotation) {
  for (int i = 0; i < frameCount(); ++i)
    if (frames_[i].site == site) {
      if (rotation) setRotation(i, true);
      return i;
    }
  const int nv = static_cast<int>(gravity.size());
  frames_.push_back({site, rotation, Eigen::Vector3d::Zero(), Matrix3X::Zero(3, nv),
                     Eigen::Matrix3d::Identity(), Matrix3X::Zero(3, nv)});
  ++frames_version_;
  return frameCount() - 1;
}

void DynamicsData::setRotation(int index, bool rotation) {
  if (frames_[index].rotation == rotation) return;
  frames_[index].rotation = rotation;
  ++frames_version_;
}

void DynamicsProvider::ensureCalc(DynamicsData& data, const VecRef& x, const VecRef& u,
                                  double dt) const {
  calc(data, x, u, dt);
}

void DynamicsProvider::vjp(DynamicsData& data, const VecRef& x, const VecRef& u, double dt,
                           const VecRef& lambda, const VecRef& rho, Vec& out_x,
                           Vec& out_u) const {
  calcDiff(data, x, u, dt);
  out_x.noalias() = data.fx.transpose() * lambda;
  out_x.head(nv()).noalias() -= data.gravity_dq.transpose() * rho;
  out_u.noalias() = data.fu.transpose() * lambda;
}

namespace {
template <class P>
std::unique_ptr<DynamicsProvider> make(std::shared_ptr<const ArmModel> model) {
  return std::make_unique<P>(std::move(model));
}
}  // namespace

const Registry<DynamicsProviderType>& dynamicsProviders() {
  static const Registry<DynamicsProviderType> table("dynamics provider",
                                                    {
                                                        {"analytic", make<AnalyticDynamics>},
                                                        {"mujoco-fd", make<MujocoFdDynamics>},
                                                    });
  return table;
}

std::unique_ptr<DynamicsProvider> makeDynamicsProvider(const std::string& name,
                                                       std::shared_ptr<const ArmModel> model) {
  return dynamicsProviders().at(name).make(std::move(model));
}

}  // namespace mpc
