// The paper's OCP as the tests use it: iiwa 14, x0 = (q0, 0), node k tracking
// the circle target at t = 2 s + k dt (the circle's start, where the paper
// starts tracking), initial guess u = g(q0).
#pragma once

#include <random>

#include "problems/costs/ee_position.h"
#include "problems/ocp.h"
#include "solvers/solver.h"

namespace mpc::test {

inline std::shared_ptr<const ArmModel> arm() {
  static auto model = ArmModel::load(std::string(MPC_SOURCE_DIR) + "/problems/models/iiwa14.xml");
  return model;
}

// The arm as the paper's authors modelled it (their lab's URDF).
inline std::shared_ptr<const ArmModel> authorsArm() {
  static auto model =
      ArmModel::load(std::string(MPC_SOURCE_DIR) + "/problems/models/iiwa14_authors.xml");
  return model;
}

// Whether names holds every one of builtin, in builtin's order: a registry
// keeps its built-in entries and may gain others, which need no test edit.
inline bool holdsInOrder(const std::vector<std::string>& names,
                         const std::vector<std::string>& builtin) {
  size_t i = 0;
  for (const std::string& n : names) i += i < builtin.size() && n == builtin[i];
  return i == builtin.size();
}

// The paper's circle: p_des + (0, r sin(w (t - 2)), r (1 - cos(w (t - 2)))) from 2 s on.
inline Eigen::Vector3d circleTarget(double t) {
  const double s = t - 2.0;
  return Eigen::Vector3d(0.6, 0.15 * std::sin(2 * s), 0.155 + 0.15 * (1 - std::cos(2 * s)));
}

// The tracking term's target at node k.
inline void setTarget(Ocp& ocp, int k, const Eigen::Vector3d& p) {
  ocp.termParams(*ocp.term<EePosition>(), k).target = p;
}
inline const Eigen::Vector3d& target(const Ocp& ocp, int k) {
  return ocp.termParams(*ocp.term<EePosition>(), k).target;
}

// The paper's OCP with these weights on a 7-dof arm, x_ref = (q0, 0).
inline OcpSettings paperSettings(const DynamicsProvider& dynamics, const CostWeights& weights,
                                 int horizon = 5, double dt_s = 0.04) {
  OcpSettings settings;
  settings.horizon = horizon;
  settings.dt_s = dt_s;
  settings.x_ref = Vec::Zero(14);
  settings.x_ref.head(7) = paperInitialConfiguration();
  const Vec none;
  settings.costs = paperTerms(weights, {dynamics, settings.x_ref, dt_s, none, none});
  return settings;
}

inline Ocp paperOcp(const std::string& provider = "analytic", int horizon = 5,
                    double dt_s = 0.04) {
  OcpSettings settings;
  settings.horizon = horizon;
  settings.dt_s = dt_s;
  Ocp ocp(makeDynamicsProvider(provider, arm()), settings);
  for (int k = 0; k <= horizon; ++k) setTarget(ocp, k, circleTarget(2.0 + k * dt_s));
  return ocp;
}

// A residual's data evaluated on dyn (its frames registered there) with
// parameters of its own, as an OcpData's node holds it.
struct ResidualOnNode {
  ResidualOnNode(const Residual& r, DynamicsData& dyn)
      : params(r.createParams()), data(r.createData()) {
    data->frames = r.addFrames(dyn);
    data->params = params.get();
  }
  std::unique_ptr<ResidualParams> params;
  std::unique_ptr<ResidualData> data;
};

// A provider's data with one frame, index 0: the model's ee site's.
inline std::unique_ptr<DynamicsData> eeData(const DynamicsProvider& provider,
                                            bool rotation = false) {
  auto d = provider.createData();
  d->addFrame(provider.model().eeSite(), rotation);
  return d;
}

inline Trajectory gravityGuess(const Ocp& ocp) {
  const auto data = ocp.createData();
  return Trajectory::constant(ocp, ocp.gravity(*data, ocp.initialState().head(ocp.nu())));
}

// A state inside the joint ranges with moderate velocities.
inline Vec randomState(std::mt19937& rng, const ArmModel& model) {
  const int n = model.nv();
  std::uniform_real_distribution<double> unit(-1, 1);
  Vec x(2 * n);
  for (int i = 0; i < n; ++i) {
    const double* range = model.mj()->jnt_range + 2 * i;
    x[i] = 0.9 * (range[0] + (range[1] - range[0]) * 0.5 * (unit(rng) + 1));
    x[n + i] = 2 * unit(rng);
  }
  return x;
}

inline Vec randomTorque(std::mt19937& rng, const ArmModel& model) {
  std::uniform_real_distribution<double> unit(-1, 1);
  Vec u(model.nv());
  for (int i = 0; i < model.nv(); ++i) u[i] = 0.5 * model.torqueUpper()[i] * unit(rng);
  return u;
}

inline bool finite(const Trajectory& t) {
  for (const Vec& x : t.xs)
    if (!x.allFinite()) return false;
  for (const Vec& u : t.us)
    if (!u.allFinite()) return false;
  return true;
}

inline double relativeError(const Mat& a, const Mat& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-12);
}

}  // namespace mpc::test
