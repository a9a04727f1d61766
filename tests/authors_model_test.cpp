// The authors' model (problems/models/iiwa14_authors.xml) against their lab's
// URDF, whose numbers are written out below from shared/reference/iiwa14.md:
// frames, inertials (the "contact" ball merged into link7), limits, and g(q)
// computed here from the table alone; and the analytic provider's derivatives
// on its full inertia tensors.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <random>
#include <string>

#include "problems/mujoco_fd.h"
#include "support.h"

namespace mpc {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// A joint of the URDF (parent -> link_i) and its child link's inertial.
struct UrdfLink {
  Vector3d origin_xyz, origin_rpy;
  double range, effort;
  double mass;
  Vector3d com;
  std::array<double, 6> inertia;  // ixx iyy izz ixy ixz iyz, about the com
};

// Rows: origin xyz, origin rpy; range, effort, mass, com; inertia.
const UrdfLink kUrdf[7] = {
    {{0, 0, 0.1575}, {0, 0, 0},
     2.96706, 320, 3.94781, {0, 0, 0},
     {0.00455, 0.00454, 0.00029, 0, 0, -0.00001}},
    {{0, 0, 0.2025}, {2.3561944901923457, -1.5707962635746238, 2.3561944901923457},
     2.0944, 320, 4.50275, {0.0003, 0.059, 0.042},
     {0.00032, 0.00010, 0.00042, 0, 0, 0}},
    {{0.2045, 0, 0}, {1.5707963267948948, -4.371139000186238e-8, 1.5707963705062866},
     2.96706, 176, 2.45520, {0, 0.03, 0.13},
     {0.00223, 0.00219, 0.00073, -0.00005, 0.00007, 0.00007}},
    {{0, 0, 0.2155}, {1.5707963705062866, 0, 0},
     2.0944, 176, 2.61155, {0, 0.067, 0.034},
     {0.03844, 0.01144, 0.04958, 0.00088, -0.00112, -0.00111}},
    {{0, 0.1845, 0}, {-1.5707963705062866, 0, 0},
     2.96706, 110, 3.41000, {0.0001, 0.021, 0.076},
     {0.00277, 0.00284, 0.00012, -0.00001, 0.00001, 0}},
    {{0, -0.0607, 0.2155}, {2.3561944901923457, -1.5707962635746238, 2.3561944901923457},
     2.0944, 40, 3.38795, {0, 0.0006, 0.0004},
     {0.00050, 0.00281, 0.00232, -0.00005, -0.00003, -0.00004}},
    {{0.081, 0, 0.0607}, {1.5707963267948948, -4.371139000186238e-8, 1.5707963705062866},
     3.05433, 40, 0.35432, {0, 0, 0.02},
     {0.00795, 0.01083, 0.00294, 0.00022, -0.00029, -0.00029}},
};
// The fixed "contact" link on L7: a ball at its frame's origin.
const Vector3d kContactOrigin(0, 0, 0.04);
const double kContactMass = 0.057, kContactInertia = 0.0000354;
const double kGravity = 9.81;

// The paper's initial configuration.
Vec paperQ0() {
  Vec q(7);
  q << 0, 1.0471975511965976, 0, -1.1344640137963142, 0.2, 0.7853981633974483, 0;
  return q;
}

// URDF rpy: about the parent's fixed x, then y, then z.
Matrix3d rpyRotation(const Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy[1], Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Vector3d::UnitX()))
      .toRotationMatrix();
}

Matrix3d tensor(const std::array<double, 6>& i) {
  Matrix3d t;
  t << i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2];
  return t;
}

struct Inertial {
  double mass;
  Vector3d com;
  Matrix3d inertia;  // about the com
};

// L7 with the contact ball folded in, as a rigid-body library merges a fixed
// child: masses add, coms average, inertias move to the joint com (parallel axis).
Inertial mergedLink7() {
  const UrdfLink& l7 = kUrdf[6];
  Inertial merged;
  merged.mass = l7.mass + kContactMass;
  merged.com = (l7.mass * l7.com + kContactMass * kContactOrigin) / merged.mass;
  const auto shifted = [&](double mass, const Vector3d& com) {
    const Vector3d d = com - merged.com;
    return Matrix3d(mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose()));
  };
  merged.inertia = tensor(l7.inertia) + shifted(l7.mass, l7.com) +
                   kContactInertia * Matrix3d::Identity() + shifted(kContactMass, kContactOrigin);
  return merged;
}

struct Frame {
  Matrix3d rot;  // link frame in the world
  Vector3d pos;
};

// Forward kinematics of the URDF: the base at the world origin, link_i =
// link_{i-1} * origin_i * Rz(q_i).
std::array<Frame, 7> urdfFrames(const Vec& q) {
  std::array<Frame, 7> frames;
  Frame parent{Matrix3d::Identity(), Vector3d::Zero()};
  for (int i = 0; i < 7; ++i) {
    frames[i].pos = parent.pos + parent.rot * kUrdf[i].origin_xyz;
    frames[i].rot = parent.rot * rpyRotation(kUrdf[i].origin_rpy) *
                    Eigen::AngleAxisd(q[i], Vector3d::UnitZ()).toRotationMatrix();
    parent = frames[i];
  }
  return frames;
}

// The torque that holds the arm still at q: joint i carries the weight of
// every mass beyond it, g_i = sum_j m_j g (z_i x (c_j - o_i)) . e_z, with the
// contact ball as its own point on L7.
Vec urdfGravity(const Vec& q) {
  const std::array<Frame, 7> frames = urdfFrames(q);
  Vec g = Vec::Zero(7);
  for (int i = 0; i < 7; ++i) {
    const Vector3d axis = frames[i].rot.col(2), origin = frames[i].pos;
    const auto weight_torque = [&](double mass, const Vector3d& com_world) {
      return mass * kGravity * axis.cross(com_world - origin).z();
    };
    for (int j = i; j < 7; ++j)
      g[i] += weight_torque(kUrdf[j].mass, frames[j].pos + frames[j].rot * kUrdf[j].com);
    g[i] += weight_torque(kContactMass, frames[6].pos + frames[6].rot * kContactOrigin);
  }
  return g;
}

int linkBody(const mjModel* m, int i) {
  return mj_name2id(m, mjOBJ_BODY, ("link" + std::to_string(i + 1)).c_str());
}

// The body's inertia tensor about its com in the body frame, from MuJoCo's
// principal moments and axes.
Matrix3d mujocoInertia(const mjModel* m, int body) {
  double rot[9];
  mju_quat2Mat(rot, m->body_iquat + 4 * body);
  const Matrix3d axes = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rot);
  return axes * Eigen::Map<const Vector3d>(m->body_inertia + 3 * body).asDiagonal() *
         axes.transpose();
}

// The arm's kinematics at q in a fresh mjData.
MjDataPtr mujocoKinematics(const ArmModel& arm, const Vec& q) {
  MjDataPtr data = arm.makeData();
  Eigen::Map<Vec>(data->qpos, arm.nv()) = q;
  mj_kinematics(arm.mj(), data.get());
  return data;
}

// MuJoCo's bias force at v = 0: g(q).
Vec mujocoGravity(const ArmModel& arm, const Vec& q) {
  MjDataPtr data = arm.makeData();
  Eigen::Map<Vec>(data->qpos, arm.nv()) = q;
  Eigen::Map<Vec>(data->qvel, arm.nv()).setZero();
  mj_forward(arm.mj(), data.get());
  return Eigen::Map<const Vec>(data->qfrc_bias, arm.nv());
}

Vec analyticGravity(const std::shared_ptr<const ArmModel>& arm, const Vec& q) {
  auto provider = makeDynamicsProvider("analytic", arm);
  auto data = provider->createData();
  Vec x(2 * arm->nv());
  x << q, Vec::Zero(arm->nv());
  provider->calc(*data, x, Vec::Zero(arm->nv()), arm->mj()->opt.timestep);
  return data->gravity;
}

TEST(AuthorsModel, EeSiteAtThePapersQ0IsItsContactPointOnBothModels) {
  const Vector3d contact(0.7134, 0.0170, 0.2228);
  for (const auto& arm : {test::authorsArm(), test::arm()}) {
    const MjDataPtr data = mujocoKinematics(*arm, paperQ0());
    const Vector3d ee = Eigen::Map<const Vector3d>(data->site_xpos + 3 * arm->eeSite());
    EXPECT_LE((ee - contact).cwiseAbs().maxCoeff(), 1e-4) << arm->path() << ": " << ee.transpose();
  }
}

TEST(AuthorsModel, LinkFramesAreTheUrdfsForwardKinematics) {
  const mjModel* m = test::authorsArm()->mj();
  Vec other(7);
  other << 0.4, -0.7, 1.1, 1.3, -2.0, -0.9, 2.5;
  for (const Vec& q : {paperQ0(), other}) {
    const MjDataPtr data = mujocoKinematics(*test::authorsArm(), q);
    const std::array<Frame, 7> frames = urdfFrames(q);
    for (int i = 0; i < 7; ++i) {
      const int body = linkBody(m, i);
      const Matrix3d rot = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
          data->xmat + 9 * body);
      EXPECT_LE((Eigen::Map<const Vector3d>(data->xpos + 3 * body) - frames[i].pos).norm(), 1e-12)
          << "link" << i + 1;
      EXPECT_LE((rot - frames[i].rot).norm(), 1e-12) << "link" << i + 1;
    }
  }
  const int ee = test::authorsArm()->eeSite();
  EXPECT_EQ(m->site_bodyid[ee], linkBody(m, 6));
  EXPECT_EQ(Eigen::Map<const Vector3d>(m->site_pos + 3 * ee), kContactOrigin);
}

TEST(AuthorsModel, MassesComsAndInertiasAreTheUrdfsWithTheBallMergedIntoLink7) {
  const mjModel* m = test::authorsArm()->mj();
  const Inertial link7 = mergedLink7();
  EXPECT_NEAR(link7.mass, 0.41132, 1e-15);
  for (int i = 0; i < 7; ++i) {
    const Inertial expected =
        i == 6 ? link7 : Inertial{kUrdf[i].mass, kUrdf[i].com, tensor(kUrdf[i].inertia)};
    const int body = linkBody(m, i);
    EXPECT_DOUBLE_EQ(m->body_mass[body], expected.mass) << "link" << i + 1;
    EXPECT_LE((Eigen::Map<const Vector3d>(m->body_ipos + 3 * body) - expected.com).norm(), 1e-15)
        << "link" << i + 1;
    // MuJoCo 2.2.2 turns fullinertia into principal moments and axes by a
    // Jacobi iteration that stops early: the tensor it keeps differs from the
    // given one by up to 2.3e-9 kg m^2 (1.7e-7 of its norm, on link7).
    EXPECT_LE((mujocoInertia(m, body) - expected.inertia).norm(), 5e-7 * expected.inertia.norm())
        << "link" << i + 1 << ":\n" << mujocoInertia(m, body) << "\nexpected\n" << expected.inertia;
  }
  const int base = mj_name2id(m, mjOBJ_BODY, "base");
  EXPECT_DOUBLE_EQ(m->body_mass[base], 5.0);
  EXPECT_LE((mujocoInertia(m, base) - Vector3d(0.05, 0.06, 0.03).asDiagonal().toDenseMatrix())
                .norm(),
            1e-15);
}

TEST(AuthorsModel, RangesAndTorqueLimitsAreTheUrdfs) {
  const auto& arm = *test::authorsArm();
  const mjModel* m = arm.mj();
  ASSERT_EQ(m->nv, 7);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(m->jnt_bodyid[j], linkBody(m, j)) << "joint" << j + 1;
    EXPECT_EQ(m->jnt_range[2 * j], -kUrdf[j].range) << "joint" << j + 1;
    EXPECT_EQ(m->jnt_range[2 * j + 1], kUrdf[j].range) << "joint" << j + 1;
    EXPECT_EQ(arm.torqueLower()[j], -kUrdf[j].effort) << "joint" << j + 1;
    EXPECT_EQ(arm.torqueUpper()[j], kUrdf[j].effort) << "joint" << j + 1;
    // The URDF sets no armature, damping or friction.
    EXPECT_EQ(m->dof_armature[j], 0) << "joint" << j + 1;
    EXPECT_EQ(m->dof_damping[j], 0) << "joint" << j + 1;
    EXPECT_EQ(m->dof_frictionloss[j], 0) << "joint" << j + 1;
  }
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.001);
  EXPECT_EQ(Eigen::Map<const Vector3d>(m->opt.gravity), Vector3d(0, 0, -kGravity));
}

TEST(AuthorsModel, GravityOfMujocoAndAnalyticIsTheUrdfTablesAtQ0AndElsewhere) {
  Vec bent(7), stretched(7);
  bent << -1.2, 0.8, 2.1, -1.9, 0.6, 1.7, -2.4;
  stretched << 0.5, -1.5, -0.3, 0.2, -2.5, -0.4, 1.0;
  for (const Vec& q : {paperQ0(), bent, stretched}) {
    const Vec expected = urdfGravity(q);
    EXPECT_LE((mujocoGravity(*test::authorsArm(), q) - expected).norm(), 1e-9 * expected.norm())
        << "q = " << q.transpose();
    EXPECT_LE((analyticGravity(test::authorsArm(), q) - expected).norm(), 1e-9 * expected.norm())
        << "q = " << q.transpose();
  }
}

TEST(AuthorsModel, AnalyticDerivativesAgreeWithCenteredMujocoFd) {
  const auto& arm = test::authorsArm();
  auto analytic = makeDynamicsProvider("analytic", arm);
  MujocoFdDynamics fd(arm, true);
  auto a = test::eeData(*analytic);
  auto b = test::eeData(fd);
  std::mt19937 rng(12);
  for (int trial = 0; trial < 10; ++trial) {
    const Vec x = test::randomState(rng, *arm);
    const Vec u = test::randomTorque(rng, *arm);
    analytic->calcDiff(*a, x, u, 0.01);
    fd.calcDiff(*b, x, u, 0.01);
    EXPECT_LT(test::relativeError(b->x_next, a->x_next), 1e-12) << "trial " << trial;
    EXPECT_LT(test::relativeError(b->fx, a->fx), 1e-6) << "trial " << trial;
    EXPECT_LT(test::relativeError(b->fu, a->fu), 1e-6) << "trial " << trial;
    EXPECT_LT(test::relativeError(b->frame(0).jac, a->frame(0).jac), 1e-9) << "trial " << trial;
    EXPECT_LT(test::relativeError(b->gravity, a->gravity), 1e-9) << "trial " << trial;
    EXPECT_LT(test::relativeError(b->gravity_dq, a->gravity_dq), 1e-6) << "trial " << trial;
  }
}

}  // namespace
}  // namespace mpc
