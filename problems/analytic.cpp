#include "problems/analytic.h"

#include <cmath>
#include <stdexcept>

namespace mpc {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
// Rows contiguous: the solves below combine whole rows.
using RowMajorMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

namespace {

// Spatial vectors are (angular; linear), taken at the world origin: a motion
// is (w; v_O), v_O the velocity of the body point passing through the origin;
// a force is (n_O; f), n_O the moment about the origin.

// Eigen's cross() on blocks is not always inlined, and it is the innermost
// operation of every pass.
template <typename A, typename B>
[[gnu::always_inline]] inline Vector3d cross(const Eigen::MatrixBase<A>& a,
                                             const Eigen::MatrixBase<B>& b) {
  return Vector3d(a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(),
                  a.x() * b.y() - a.y() * b.x());
}

// Fixed-size halves rather than a comma initialiser, whose generic block
// assignment GCC 12 misreads as reading past a Vector3d (-Warray-bounds).
[[gnu::always_inline]] inline Vec6 spatial(const Vector3d& angular, const Vector3d& linear) {
  Vec6 r;
  r.head<3>() = angular;
  r.tail<3>() = linear;
  return r;
}

// a x b, for motions a and b.
[[gnu::always_inline]] inline Vec6 crossMotion(const Vec6& a, const Vec6& b) {
  Vec6 r;
  r.head<3>() = cross(a.head<3>(), b.head<3>());
  r.tail<3>() = cross(a.head<3>(), b.tail<3>()) + cross(a.tail<3>(), b.head<3>());
  return r;
}

// a x* f, for a motion a and a force f.
[[gnu::always_inline]] inline Vec6 crossForce(const Vec6& a, const Vec6& f) {
  Vec6 r;
  r.head<3>() = cross(a.head<3>(), f.head<3>()) + cross(a.tail<3>(), f.tail<3>());
  r.tail<3>() = cross(a.head<3>(), f.tail<3>());
  return r;
}

// A spatial inertia in the world frame, in the 10 numbers that define it
// (instead of a dense 6x6): mass, first moment m c, and rotational inertia
// about the origin.
struct Inertia {
  double m;
  Vector3d h;
  Matrix3d I;

  void setZero() {
    m = 0;
    h.setZero();
    I.setZero();
  }
  Inertia& operator+=(const Inertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }
  [[gnu::always_inline]] Vec6 operator*(const Vec6& y) const {
    Vec6 r;
    r.head<3>() = I * y.head<3>() + cross(h, y.tail<3>());
    r.tail<3>() = m * y.tail<3>() - cross(h, y.head<3>());
    return r;
  }
};

// The derivative of v x* (I v) carries B(v) y = v x* (I y) - I (v x y), a
// symmetric 6x6 matrix whose linear-linear block vanishes and whose
// angular-linear block is [p]x, p the linear momentum (the linear half of
// I v). So B, and its sums over subtrees, are stored as the angular-angular
// block alone; p comes from the momentum stored beside it.
Matrix3d coriolisBlock(const Inertia& inertia, const Vec6& v) {
  const Vector3d w = v.head<3>(), vo = v.tail<3>();
  Matrix3d a;
  for (int c = 0; c < 3; ++c) a.col(c) = cross(w, inertia.I.col(c));
  Matrix3d b = a + a.transpose() - inertia.h * vo.transpose() - vo * inertia.h.transpose();
  b.diagonal().array() += 2 * vo.dot(inertia.h);
  return b;
}

// B y, with B given by its angular block and p (see coriolisBlock).
[[gnu::always_inline]] inline Vec6 applyCoriolis(const Matrix3d& block, const Vector3d& p,
                                                 const Vec6& y) {
  Vec6 r;
  r.head<3>() = block * y.head<3>() + cross(p, y.tail<3>());
  r.tail<3>() = cross(y.head<3>(), p);
  return r;
}

Matrix3d axisAngle(const Vector3d& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix3d r = (1 - c) * axis * axis.transpose();
  r.diagonal().array() += c;
  r(0, 1) -= s * axis.z();
  r(1, 0) += s * axis.z();
  r(0, 2) += s * axis.y();
  r(2, 0) -= s * axis.y();
  r(1, 2) -= s * axis.x();
  r(2, 1) += s * axis.x();
  return r;
}

Matrix3d quatToMatrix(const mjtNum* quat) {
  mjtNum mat[9];
  mju_quat2Mat(mat, quat);
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
}

std::string nameOf(const mjModel* m, mjtObj type, int id) {
  const char* name = mj_id2name(m, type, id);
  return name ? "'" + std::string(name) + "'" : "#" + std::to_string(id);
}

}  // namespace

struct AnalyticData : DynamicsData {
  AnalyticData(int nbody, int nv)
      : DynamicsData(nv),
        rot(nbody, Matrix3d::Identity()),
        pos(nbody, Vector3d::Zero()),
        dof(nv),
        mass(Mat::Zero(nv, nv)),
        qdd(Vec::Zero(nv)),
        rhs(RowMajorMat::Zero(nv, 3 * nv)),
        held_x(Vec::Zero(2 * nv)),
        held_u(Vec::Zero(nv)) {}

  struct Dof {
    Vec6 S;       // motion axis
    Vec6 v, a;    // velocity and acceleration (the base accelerates at -gravity)
    Inertia I;    // the bodies this dof moves last
    Inertia Ic;   // its whole subtree
    Vec6 F;       // force the subtree needs: sum of I a + v x* I v
    Vec6 H;       // momentum of the subtree
    Matrix3d Bc;  // sum over the subtree of coriolisBlock
    Vec6 alpha;   // the part of a due to qdd
    Vec6 Fa;      // subtree sum of I alpha
    Vec6 U;       // Ic S
    Vec6 dv;      // v_parent x S: what a change of q_j adds to the subtree's velocities
    // The dot products that give the RNEA derivatives, packed so that one
    // small product yields an entry of dID/dq, dID/dqd and dg/dq at once:
    // for j an ancestor of i (or i itself), below[j] * left[i] is
    // (dID_i/dq_j, dID_i/dqd_j, dg_i/dq_j), and above[i] * S_j is the same
    // with i and j swapped.
    Eigen::Matrix<double, 12, 1> left;  // (U; Bc S - S x* H)
    Eigen::Matrix<double, 3, 12> below;
    Eigen::Matrix<double, 3, 6> above;  // rows: dF/dq_i, dF/dqd_i, and dF/dq_i of the weight
    // vjp() (which also uses alpha, Fa and dv): with nu the torque-space
    // adjoint and rho the gravity residual's gradient,
    Vec6 w, wg;   // sums of nu_i S_i and rho_i S_i over the dof and its ancestors
    Vec6 P;       // subtree sum of I w
    Vector3d pg;  // subtree sum of the linear half of I wg
    Vec6 G;       // subtree sum of v x* (I w) - w x* (I v) - I (v x w)
  };

  std::vector<Matrix3d> rot;  // per body, world frame
  std::vector<Vector3d> pos;
  std::vector<Dof> dof;
  Mat mass;  // lower triangle: M, then its factor
  Vec qdd;
  RowMajorMat rhs;  // [dID/dq, dID/dv + D, 1], overwritten with M^-1 times it
  // The (x, u, dt) that calc()'s results here belong to, when holds_values:
  // calcDiff() leaves a and F with qdd's part added, and kinematics() a
  // different q, so both clear it.
  // held_frames: the frames' version they were computed for (a frame may
  // have been added, or its rotation turned on, since).
  bool holds_values = false;
  unsigned held_frames = 0;
  Vec held_x, held_u;
  double held_dt = 0;

  bool holds(const VecRef& x, const VecRef& u, double dt) const {
    return holds_values && held_frames == framesVersion() && held_dt == dt && held_x == x &&
           held_u == u;
  }
};

AnalyticDynamics::AnalyticDynamics(std::shared_ptr<const ArmModel> model)
    : DynamicsProvider(std::move(model)) {
  const mjModel* m = model_->mj();
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument("model file " + model_->path() + ": " + what);
  };
  const std::string unmodelled = ", which the analytic provider does not model";
  for (int j = 0; j < m->njnt; ++j) {
    const std::string joint = "joint " + nameOf(m, mjOBJ_JOINT, j);
    const int type = m->jnt_type[j];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE)
      fail(joint + (type == mjJNT_BALL ? " is a ball joint" : " is a free joint") +
           "; the analytic provider supports hinge and slide joints only");
    if (m->jnt_stiffness[j] != 0) fail(joint + " has stiffness" + unmodelled);
  }
  for (int b = 0; b < m->nbody; ++b)
    if (m->body_mocapid[b] >= 0)
      fail("body " + nameOf(m, mjOBJ_BODY, b) + " is a mocap body" + unmodelled);
  if (m->ntendon > 0) fail("it has tendons (" + nameOf(m, mjOBJ_TENDON, 0) + ")" + unmodelled);
  if (m->neq > 0)
    fail("it has equality constraints (" + nameOf(m, mjOBJ_EQUALITY, 0) + ")" + unmodelled);
  if (m->opt.density != 0 || m->opt.viscosity != 0) fail("it has fluid forces" + unmodelled);

  const bool passive = !(m->opt.disableflags & mjDSBL_PASSIVE);
  dofs_.resize(m->nv);
  // Joints are hinges and slides, so joint j owns dof and qpos address jnt_dofadr[j].
  for (int j = 0; j < m->njnt; ++j) {
    const int k = m->jnt_dofadr[j];
    Dof& dof = dofs_[k];
    dof.parent = m->dof_parentid[k];
    dof.hinge = m->jnt_type[j] == mjJNT_HINGE;
    dof.axis = Eigen::Map<const Vector3d>(m->jnt_axis + 3 * j);
    dof.anchor = Eigen::Map<const Vector3d>(m->jnt_pos + 3 * j);
    dof.qpos0 = m->qpos0[m->jnt_qposadr[j]];
    dof.armature = m->dof_armature[k];
    dof.damping = passive ? m->dof_damping[k] : 0.0;
  }
  // MuJoCo numbers bodies and dofs so that parents come before children; the
  // passes below rely on it.
  bodies_.resize(m->nbody);
  for (int b = 0; b < m->nbody; ++b) {
    Body& body = bodies_[b];
    body.parent = m->body_parentid[b];
    body.first_dof = m->body_dofadr[b];
    body.end_dof = body.first_dof + m->body_dofnum[b];
    body.dof = b == 0 ? -1 : m->body_dofnum[b] > 0 ? body.end_dof - 1 : bodies_[body.parent].dof;
    body.rot = quatToMatrix(m->body_quat + 4 * b);
    body.pos = Eigen::Map<const Vector3d>(m->body_pos + 3 * b);
    body.mass = m->body_mass[b];
    body.com = Eigen::Map<const Vector3d>(m->body_ipos + 3 * b);
    const Matrix3d principal = quatToMatrix(m->body_iquat + 4 * b);
    body.inertia = principal * Eigen::Map<const Vector3d>(m->body_inertia + 3 * b).asDiagonal() *
                   principal.transpose();
  }
  for (int s = 0; s < m->nsite; ++s)
    sites_.push_back({m->site_bodyid[s], Eigen::Map<const Vector3d>(m->site_pos + 3 * s),
                      quatToMatrix(m->site_quat + 4 * s)});
  gravity_ = m->opt.disableflags & mjDSBL_GRAVITY
                 ? Vector3d::Zero()
                 : Vector3d(Eigen::Map<const Vector3d>(m->opt.gravity));
}

std::unique_ptr<DynamicsData> AnalyticDynamics::createData() const {
  return std::make_unique<AnalyticData>(static_cast<int>(bodies_.size()), nv());
}

void AnalyticDynamics::forwardKinematics(AnalyticData& d, const VecRef& q) const {
  for (std::size_t b = 1; b < bodies_.size(); ++b) {
    const Body& body = bodies_[b];
    const Matrix3d& parent_rot = d.rot[body.parent];
    Matrix3d rot = parent_rot * body.rot;
    Vector3d pos = d.pos[body.parent] + parent_rot * body.pos;
    // A body's joints act in sequence, each about its axis in the frame the
    // previous ones left (as mj_kinematics composes them).
    for (int k = body.first_dof; k < body.end_dof; ++k) {
      const Dof& dof = dofs_[k];
      const Vector3d axis = rot * dof.axis;
      Vec6& S = d.dof[k].S;
      if (dof.hinge) {
        const Vector3d anchor = pos + rot * dof.anchor;
        rot = rot * axisAngle(dof.axis, q[k] - dof.qpos0);
        pos = anchor - rot * dof.anchor;
        S = spatial(axis, cross(anchor, axis));
      } else {
        pos += (q[k] - dof.qpos0) * axis;
        S = spatial(Vector3d::Zero(), axis);
      }
    }
    d.rot[b] = rot;
    d.pos[b] = pos;
  }
}

void AnalyticDynamics::frames(AnalyticData& d, bool with_jacobian) const {
  for (int i = 0; i < d.frameCount(); ++i) {
    Frame& f = d.frame(i);
    site(d, f, with_jacobian);
    siteRotation(d, f, with_jacobian);
  }
}

void AnalyticDynamics::site(AnalyticData& d, Frame& f, bool with_jacobian) const {
  const Site& s = sites_[f.site];
  f.pos = d.pos[s.body] + d.rot[s.body] * s.pos;
  if (!with_jacobian) return;
  // Velocity of the point at pos under S: v_O + w x pos. The cross product's
  // roundings are spelled out: which product of each component GCC fuses
  // into an FMA depends on how it vectorises the loop, so jac would move in
  // its last bit with the code around it.
  const Vector3d& p = f.pos;
  for (int k = bodies_[s.body].dof; k >= 0; k = dofs_[k].parent) {
    const Vec6& S = d.dof[k].S;
    const double wx = S[0], wy = S[1], wz = S[2];
    f.jac.col(k) = S.tail<3>() + Vector3d(std::fma(wy, p.z(), -(wz * p.y())),
                                          std::fma(wz, p.x(), -(wx * p.z())),
                                          std::fma(wx, p.y(), -(wy * p.x())));
  }
}

void AnalyticDynamics::siteRotation(AnalyticData& d, Frame& f, bool with_jacobian) const {
  if (!f.rotation) return;
  const Site& s = sites_[f.site];
  f.rot = d.rot[s.body] * s.rot;
  if (!with_jacobian) return;
  // The angular velocity is S's angular half (zero for a slide).
  for (int k = bodies_[s.body].dof; k >= 0; k = dofs_[k].parent)
    f.ang_jac.col(k) = d.dof[k].S.head<3>();
}

void AnalyticDynamics::dynamics(AnalyticData& d, const VecRef& v, const VecRef& u,
                                bool with_momenta) const {
  const int n = nv();
  for (auto& dof : d.dof) dof.I.setZero();
  for (std::size_t b = 1; b < bodies_.size(); ++b) {
    const Body& body = bodies_[b];
    if (body.dof < 0) continue;  // welded to the world: no effect on the dynamics
    const Matrix3d& rot = d.rot[b];
    const Vector3d com = d.pos[b] + rot * body.com;
    Inertia world;
    world.m = body.mass;
    world.h = body.mass * com;
    world.I.noalias() = rot * body.inertia * rot.transpose() - world.h * com.transpose();
    world.I.diagonal().array() += world.h.dot(com);
    d.dof[body.dof].I += world;
  }

  const Vec6 base_acceleration = spatial(Vector3d::Zero(), -gravity_);
  for (int k = 0; k < n; ++k) {
    AnalyticData::Dof& dof = d.dof[k];
    const int parent = dofs_[k].parent;
    const Vec6 S_qd = dof.S * v[k];
    if (parent >= 0) {
      dof.v = d.dof[parent].v + S_qd;
      dof.a = d.dof[parent].a + crossMotion(dof.v, S_qd);
    } else {
      dof.v = S_qd;
      dof.a = base_acceleration;
    }
    const Vec6 h = dof.I * dof.v;
    dof.F = dof.I * dof.a + crossForce(dof.v, h);
    dof.Ic = dof.I;
    if (with_momenta) {
      dof.H = h;
      dof.Bc = coriolisBlock(dof.I, dof.v);
    }
  }
  for (int k = n - 1; k >= 0; --k) {
    const int parent = dofs_[k].parent;
    if (parent < 0) continue;
    AnalyticData::Dof &dof = d.dof[k], &up = d.dof[parent];
    up.Ic += dof.Ic;
    up.F += dof.F;
    if (with_momenta) {
      up.H += dof.H;
      up.Bc += dof.Bc;
    }
  }

  // M_kj = S_k . Ic_k S_j for j an ancestor of k; other pairs stay zero.
  for (int k = 0; k < n; ++k) {
    AnalyticData::Dof& dof = d.dof[k];
    dof.U = dof.Ic * dof.S;
    for (int j = k; j >= 0; j = dofs_[j].parent) d.mass(k, j) = dof.U.dot(d.dof[j].S);
    d.mass(k, k) += dofs_[k].armature;
    d.qdd[k] = u[k] - dofs_[k].damping * v[k] - dof.S.dot(dof.F);
    // The subtree's weight, -m g at its com: its moment about the origin is g x (m c).
    d.gravity[k] =
        dof.S.head<3>().dot(cross(gravity_, dof.Ic.h)) - dof.Ic.m * dof.S.tail<3>().dot(gravity_);
  }
  factorMass(d.mass);
  solveMass(d.mass, d.qdd.data(), 1);
}

void AnalyticDynamics::derivatives(AnalyticData& d, double dt) const {
  const int n = nv();
  // From the accelerations at qdd = 0 (which gave the bias) to those at qdd,
  // and the subtree forces with them.
  for (int k = 0; k < n; ++k) {
    AnalyticData::Dof& dof = d.dof[k];
    const int parent = dofs_[k].parent;
    dof.alpha = dof.S * d.qdd[k];
    if (parent >= 0) dof.alpha += d.dof[parent].alpha;
    dof.a += dof.alpha;
    dof.Fa = dof.I * dof.alpha;
  }
  for (int k = n - 1; k >= 0; --k) {
    AnalyticData::Dof& dof = d.dof[k];
    dof.F += dof.Fa;
    const int parent = dofs_[k].parent;
    if (parent >= 0) d.dof[parent].Fa += dof.Fa;
  }

  // A change of q_j moves the subtree of j rigidly about S_j. Quantities that
  // move along (S_k, I_k, and the parts of v_k, a_k built inside the subtree)
  // change by the cross product with S_j, which cancels in S_k . F_k; what
  // remains comes from the parent's velocity and acceleration staying put:
  // v_k gains dv = v_parent x S_j and a_k gains z + dv x v_k. Derivatives in
  // qd_j follow the same pattern. Each dof gets the vectors whose dot products
  // with its ancestors' and descendants' give the entries.
  const Vec6 base_acceleration = spatial(Vector3d::Zero(), -gravity_);
  for (int k = 0; k < n; ++k) {
    AnalyticData::Dof& dof = d.dof[k];
    const int parent = dofs_[k].parent;
    const Vector3d p = dof.H.tail<3>();
    Vec6 z;  // what a change of q_j adds to the subtree's accelerations, besides dv x v_k
    if (parent >= 0) {
      const Vec6& v_parent = d.dof[parent].v;
      dof.dv = crossMotion(v_parent, dof.S);
      z = crossMotion(d.dof[parent].a, dof.S) + crossMotion(v_parent, dof.dv);
    } else {
      dof.dv.setZero();
      z = crossMotion(base_acceleration, dof.S);
    }
    const Vec6 W = applyCoriolis(dof.Bc, p, dof.S);
    const Vec6 SxH = crossForce(dof.S, dof.H);
    // The same for the gravity load alone (v = 0, a = -gravity): the weight
    // (g x m c; -m g), and z = (0; w).
    const Vector3d w = cross(dof.S.head<3>(), gravity_);
    const Vec6 weight = spatial(cross(gravity_, dof.Ic.h), -dof.Ic.m * gravity_);
    const Vec6 z_gravity_load = spatial(cross(dof.Ic.h, w), dof.Ic.m * w);
    dof.left.head<6>() = dof.U;
    dof.left.tail<6>() = W - SxH;
    dof.below.row(0).head<6>() = z.transpose();
    dof.below.row(0).tail<6>() = dof.dv.transpose();
    dof.below.row(1).head<6>() = 2 * dof.dv.transpose();
    dof.below.row(1).tail<6>() = dof.S.transpose();
    dof.below.row(2).setZero();
    dof.below.row(2).segment<3>(3) = w.transpose();
    dof.above.row(0) = (crossForce(dof.S, dof.F) + dof.Ic * z + crossForce(dof.dv, dof.H) +
                        applyCoriolis(dof.Bc, p, dof.dv))
                           .transpose();
    dof.above.row(1) = (W + SxH + 2 * (dof.Ic * dof.dv)).transpose();
    dof.above.row(2) = (crossForce(dof.S, weight) + z_gravity_load).transpose();
  }

  // rhs(i, j): dID_i/dq_j, rhs(i, n + j): dID_i/dqd_j; zero unless i and j
  // lie on one path to the root.
  d.rhs.setZero();
  for (int i = 0; i < n; ++i) {
    const AnalyticData::Dof& di = d.dof[i];
    for (int j = i; j >= 0; j = dofs_[j].parent) {
      const AnalyticData::Dof& dj = d.dof[j];
      const Vector3d below = dj.below * di.left;
      d.rhs(i, j) = below[0];
      d.rhs(i, n + j) = below[1];
      d.gravity_dq(i, j) = below[2];
      if (j == i) continue;
      const Vector3d above = di.above * dj.S;
      d.rhs(j, i) = above[0];
      d.rhs(j, n + i) = above[1];
      d.gravity_dq(j, i) = above[2];
    }
    d.rhs(i, n + i) += dofs_[i].damping;
    d.rhs(i, 2 * n + i) = 1;
  }
  solveMass(d.mass, d.rhs.data(), 3 * n);

  // rhs is now [-da/dq, -da/dv, M^-1]; v' = v + dt a, q' = q + dt v'.
  const auto da_dq = -d.rhs.leftCols(n);
  const auto da_dv = -d.rhs.middleCols(n, n);
  const auto m_inv = d.rhs.rightCols(n);
  d.fx.topLeftCorner(n, n) = (dt * dt) * da_dq;
  d.fx.topLeftCorner(n, n).diagonal().array() += 1;
  d.fx.topRightCorner(n, n) = (dt * dt) * da_dv;
  d.fx.topRightCorner(n, n).diagonal().array() += dt;
  d.fx.bottomLeftCorner(n, n) = dt * da_dq;
  d.fx.bottomRightCorner(n, n) = dt * da_dv;
  d.fx.bottomRightCorner(n, n).diagonal().array() += 1;
  d.fu.topRows(n) = (dt * dt) * m_inv;
  d.fu.bottomRows(n) = dt * m_inv;
}

// lambda = (lq, lv) meets v' = v + dt a, q' = q + dt v' as
//   lambda . dx' = lq . dq + (dt lq + lv) . dv + mu . da,  mu = dt^2 lq + dt lv,
// and ID(q, v, a) + D v = u gives mu . da = nu . (du - dID/dq dq - (dID/dv + D) dv)
// with nu = M^-1 mu. So fu^T lambda = nu, and fx^T lambda needs the gradient
// of phi = nu . ID(q, v, a) at a fixed. Summed over the bodies,
// phi = sum_k w_k . f_k with w_k = sum of nu_i S_i over k's path and
// f_k = I_k a_k + v_k x* (I_k v_k). A change of q_j moves the subtree of j
// rigidly about S_j, and the part of it that moves w, v, a and I along
// cancels in the dot product; what remains is the parent p's w, v and a
// staying put: w_k gains w_p x S_j, v_k gains c = v_p x S_j, a_k gains
// z + c x v_k with z = a_p x S_j + v_p x c (as in derivatives()). Summed
// over the subtree, with F, P and G the subtree sums of f, I w and
// v x* (I w) - w x* (I v) - I (v x w):
//   dphi/dq_j  = (w_p x S_j) . F_j + P_j . z_j + c . G_j,
//   dphi/dqd_j = S_j . G_j + 2 P_j . c,
// since a change of qd_j adds S_j to v_k and S_j x v_k - 2 S_j x v_p to a_k.
// rho . g(q) is the same sum with v = 0 and every a_k = -gravity: c and G
// vanish, w becomes wg and F_j the subtree's weight.
void AnalyticDynamics::reverse(AnalyticData& d, double dt, const VecRef& lambda,
                               const VecRef& rho, Vec& out_x, Vec& out_u) const {
  const int n = nv();
  const auto lq = lambda.head(n), lv = lambda.tail(n);
  out_x.resize(2 * n);
  out_u = (dt * dt) * lq + dt * lv;
  solveMass(d.mass, out_u.data(), 1);
  const Vec& nu = out_u;

  // calc() left a and F without qdd's part; alpha and Fa add it here, so
  // that the values stay reusable.
  for (int k = 0; k < n; ++k) {
    AnalyticData::Dof& dof = d.dof[k];
    const int parent = dofs_[k].parent;
    dof.alpha = dof.S * d.qdd[k];
    dof.w = dof.S * nu[k];
    dof.wg = dof.S * rho[k];
    if (parent >= 0) {
      const AnalyticData::Dof& up = d.dof[parent];
      dof.alpha += up.alpha;
      dof.w += up.w;
      dof.wg += up.wg;
    }
    const Vec6 Iw = dof.I * dof.w;
    dof.Fa = dof.I * dof.alpha;
    dof.P = Iw;
    dof.pg = dof.I.m * dof.wg.tail<3>() - cross(dof.I.h, dof.wg.head<3>());
    dof.G = crossForce(dof.v, Iw) - crossForce(dof.w, dof.I * dof.v) -
            dof.I * crossMotion(dof.v, dof.w);
  }

  for (int k = n - 1; k >= 0; --k) {
    AnalyticData::Dof& dof = d.dof[k];
    const int parent = dofs_[k].parent;
    const Vec6 F = dof.F + dof.Fa;
    const Vec6 weight = spatial(cross(gravity_, dof.Ic.h), -dof.Ic.m * gravity_);
    // z at v = 0 and a = -gravity is (0; gravity_axis): only linear halves meet it.
    const Vector3d gravity_axis = cross(dof.S.head<3>(), gravity_);
    double phi_q, phi_v, gravity_q;
    if (parent >= 0) {
      AnalyticData::Dof& up = d.dof[parent];
      const Vec6 c = crossMotion(up.v, dof.S);
      const Vec6 z = crossMotion(up.a + up.alpha, dof.S) + crossMotion(up.v, c);
      phi_q = crossMotion(up.w, dof.S).dot(F) + dof.P.dot(z) + c.dot(dof.G);
      phi_v = dof.S.dot(dof.G) + 2 * dof.P.dot(c);
      gravity_q = crossMotion(up.wg, dof.S).dot(weight) + dof.pg.dot(gravity_axis);
      up.Fa += dof.Fa;
      up.P += dof.P;
      up.pg += dof.pg;
      up.G += dof.G;
    } else {
      phi_q = dof.P.tail<3>().dot(gravity_axis);
      phi_v = dof.S.dot(dof.G);
      gravity_q = dof.pg.dot(gravity_axis);
    }
    out_x[k] = lq[k] - phi_q - gravity_q;
    out_x[n + k] = dt * lq[k] + lv[k] - phi_v - dofs_[k].damping * nu[k];
  }
}

void AnalyticDynamics::factorMass(Mat& m) const {
  for (int k = nv() - 1; k >= 0; --k)
    for (int i = dofs_[k].parent; i >= 0; i = dofs_[i].parent) {
      const double l = m(k, i) / m(k, k);
      for (int j = i; j >= 0; j = dofs_[j].parent) m(i, j) -= l * m(k, j);
      m(k, i) = l;
    }
}

void AnalyticDynamics::solveMass(const Mat& factor, double* b, int cols) const {
  const int n = nv();
  // Row k of b starts at b + k * cols; the loops over a row vectorise.
  const auto subtract = [&](int target, double l, int source) {
    double* t = b + target * cols;
    const double* s = b + source * cols;
    for (int c = 0; c < cols; ++c) t[c] -= l * s[c];
  };
  for (int k = n - 1; k >= 0; --k)
    for (int i = dofs_[k].parent; i >= 0; i = dofs_[i].parent) subtract(i, factor(k, i), k);
  for (int k = 0; k < n; ++k) {
    const double inv = 1 / factor(k, k);
    for (int c = 0; c < cols; ++c) b[k * cols + c] *= inv;
  }
  for (int k = 0; k < n; ++k)
    for (int i = dofs_[k].parent; i >= 0; i = dofs_[i].parent) subtract(k, factor(k, i), i);
}

void AnalyticDynamics::integrate(AnalyticData& d, const VecRef& x, double dt) const {
  const int n = nv();
  d.x_next.tail(n) = x.tail(n) + dt * d.qdd;
  d.x_next.head(n) = x.head(n) + dt * d.x_next.tail(n);
}

void AnalyticDynamics::values(AnalyticData& d, const VecRef& x, const VecRef& u, double dt) const {
  const int n = nv();
  forwardKinematics(d, x.head(n));
  frames(d, false);
  dynamics(d, x.tail(n), u, false);
  integrate(d, x, dt);
  d.held_x = x;
  d.held_u = u;
  d.held_dt = dt;
  d.holds_values = true;
  d.held_frames = d.framesVersion();
}

void AnalyticDynamics::calc(DynamicsData& data, const VecRef& x, const VecRef& u, double dt) const {
  values(static_cast<AnalyticData&>(data), x, u, dt);
}

void AnalyticDynamics::ensureCalc(DynamicsData& data, const VecRef& x, const VecRef& u,
                                  double dt) const {
  auto& d = static_cast<AnalyticData&>(data);
  if (!d.holds(x, u, dt)) values(d, x, u, dt);
}

void AnalyticDynamics::vjp(DynamicsData& data, const VecRef& x, const VecRef& u, double dt,
                           const VecRef& lambda, const VecRef& rho, Vec& out_x,
                           Vec& out_u) const {
  auto& d = static_cast<AnalyticData&>(data);
  if (!d.holds(x, u, dt)) values(d, x, u, dt);
  frames(d, true);
  reverse(d, dt, lambda, rho, out_x, out_u);
}

void AnalyticDynamics::calcDiff(DynamicsData& data, const VecRef& x, const VecRef& u,
                                double dt) const {
  auto& d = static_cast<AnalyticData&>(data);
  const int n = nv();
  d.holds_values = false;
  forwardKinematics(d, x.head(n));
  frames(d, true);
  dynamics(d, x.tail(n), u, true);
  derivatives(d, dt);
  integrate(d, x, dt);
}

void AnalyticDynamics::kinematics(DynamicsData& data, const VecRef& q, bool with_jacobian) const {
  auto& d = static_cast<AnalyticData&>(data);
  d.holds_values = false;
  forwardKinematics(d, q);
  frames(d, with_jacobian);
}

}  // namespace mpc
