#include "problems/mujoco_fd.h"

namespace mpc {

namespace {
// The perturbation: about sqrt(machine epsilon) for states and torques of order 1.
constexpr double kEps = 1e-6;
}  // namespace

struct MujocoFdDynamics::Data : DynamicsData {
  Data(const mjModel* m, int nv)
      : DynamicsData(nv), mj(mj_makeData(m)), x(2 * nv), u(nv), x_plus(2 * nv),
        x_minus(2 * nv), g_plus(nv), g_minus(nv), jac_row_major(3, nv),
        ang_jac_row_major(3, nv) {}
  MjDataPtr mj;
  Vec x, u, x_plus, x_minus, g_plus, g_minus;  // perturbation scratch
  // mj_jacSite's layout: jacp, jacr
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jac_row_major, ang_jac_row_major;
};

namespace {
// The frames' positions, and rotations where asked, from mj's kinematics.
void readSites(DynamicsData& d, const mjData* mj) {
  for (int i = 0; i < d.frameCount(); ++i) {
    Frame& f = d.frame(i);
    f.pos = Eigen::Map<const Eigen::Vector3d>(mj->site_xpos + 3 * f.site);
    if (f.rotation)
      f.rot = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mj->site_xmat +
                                                                             9 * f.site);
  }
}
}  // namespace

MujocoFdDynamics::MujocoFdDynamics(std::shared_ptr<const ArmModel> model, bool centered)
    : DynamicsProvider(std::move(model)),
      free_space_(mj_copyModel(nullptr, model_->mj())),
      centered_(centered) {
  free_space_->opt.disableflags |= mjDSBL_CONSTRAINT;
}

std::unique_ptr<DynamicsData> MujocoFdDynamics::createData() const {
  return std::make_unique<Data>(free_space_.get(), nv());
}

void MujocoFdDynamics::step(Data& d, const VecRef& x, const VecRef& u, double dt,
                            Vec& x_next) const {
  const int n = nv();
  mjData* mj = d.mj.get();
  Eigen::Map<Vec>(mj->qpos, n) = x.head(n);
  Eigen::Map<Vec>(mj->qvel, n) = x.tail(n);
  Eigen::Map<Vec>(mj->qfrc_applied, n) = u;
  mj_forward(free_space_.get(), mj);
  x_next.tail(n) = x.tail(n) + dt * Eigen::Map<const Vec>(mj->qacc, n);
  x_next.head(n) = x.head(n) + dt * x_next.tail(n);
}

void MujocoFdDynamics::gravity(Data& d, const VecRef& q, Vec& g) const {
  const int n = nv();
  const mjModel* m = free_space_.get();
  mjData* mj = d.mj.get();
  Eigen::Map<Vec>(mj->qpos, n) = q;
  Eigen::Map<Vec>(mj->qvel, n).setZero();
  mj_kinematics(m, mj);
  mj_comPos(m, mj);
  mj_comVel(m, mj);
  mj_rne(m, mj, 0, g.data());
}

void MujocoFdDynamics::calc(DynamicsData& data, const VecRef& x, const VecRef& u,
                            double dt) const {
  auto& d = static_cast<Data&>(data);
  step(d, x, u, dt, d.x_next);
  readSites(d, d.mj.get());
  gravity(d, x.head(nv()), d.gravity);
}

void MujocoFdDynamics::calcDiff(DynamicsData& data, const VecRef& x, const VecRef& u,
                                double dt) const {
  auto& d = static_cast<Data&>(data);
  const int n = nv();
  kinematics(d, x.head(n), true);
  calc(d, x, u, dt);
  const double scale = centered_ ? 0.5 / kEps : 1.0 / kEps;
  d.x = x;
  d.u = u;
  for (int i = 0; i < 3 * n; ++i) {
    double& p = i < 2 * n ? d.x[i] : d.u[i - 2 * n];
    const double nominal = p;
    p = nominal + kEps;
    step(d, d.x, d.u, dt, d.x_plus);
    if (centered_) {
      p = nominal - kEps;
      step(d, d.x, d.u, dt, d.x_minus);
    } else {
      d.x_minus = d.x_next;
    }
    p = nominal;
    auto column = i < 2 * n ? d.fx.col(i) : d.fu.col(i - 2 * n);
    column = scale * (d.x_plus - d.x_minus);
  }
  for (int i = 0; i < n; ++i) {
    double& p = d.x[i];
    const double nominal = p;
    p = nominal + kEps;
    gravity(d, d.x.head(n), d.g_plus);
    if (centered_) {
      p = nominal - kEps;
      gravity(d, d.x.head(n), d.g_minus);
    } else {
      d.g_minus = d.gravity;
    }
    p = nominal;
    d.gravity_dq.col(i) = scale * (d.g_plus - d.g_minus);
  }
}

void MujocoFdDynamics::kinematics(DynamicsData& data, const VecRef& q, bool with_jacobian) const {
  auto& d = static_cast<Data&>(data);
  const int n = nv();
  const mjModel* m = free_space_.get();
  mjData* mj = d.mj.get();
  Eigen::Map<Vec>(mj->qpos, n) = q;
  mj_kinematics(m, mj);
  readSites(d, mj);
  if (!with_jacobian) return;
  mj_comPos(m, mj);
  for (int i = 0; i < d.frameCount(); ++i) {
    Frame& f = d.frame(i);
    mj_jacSite(m, mj, d.jac_row_major.data(), f.rotation ? d.ang_jac_row_major.data() : nullptr,
               f.site);
    f.jac = d.jac_row_major;
    if (f.rotation) f.ang_jac = d.ang_jac_row_major;
  }
}

}  // namespace mpc
