// The analytic provider against MuJoCo (values) and against central finite
// differences of itself (derivatives), on the iiwa and on a small model that
// exercises what the arm does not: branching, slide joints, two joints in one
// body, welded bodies, qpos0 != 0, armature, damping, off-diagonal inertia,
// oblique gravity.
#include "problems/analytic.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <stdexcept>

#include "problems/dynamics.h"
#include "support.h"

namespace mpc {
namespace {

const char* const kBranchedXml = R"(
<mujoco model="branched">
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0.4 -0.3 -9.7"/>
  <default>
    <joint damping="0.3" armature="0.05"/>
    <motor ctrllimited="true" ctrlrange="-30 30" gear="1"/>
  </default>
  <worldbody>
    <body name="base" pos="0.1 -0.2 0.3" quat="0.9 0.1 0.3 -0.2">
      <inertial pos="0.01 0 0.02" mass="3" diaginertia="0.03 0.03 0.02"/>
      <body name="trunk" pos="0.02 0.03 0.1" quat="1 0.2 -0.1 0.3">
        <joint name="h0" axis="0.3 1 0.2" pos="0.05 0.02 -0.03" range="-2 2"/>
        <inertial pos="0.02 0.01 0.05" mass="2" fullinertia="0.05 0.04 0.03 0.004 -0.003 0.002"/>
        <body name="slider" pos="0.1 0 0.2">
          <joint name="s1" type="slide" axis="1 0.2 0.1" ref="0.05" range="-0.3 0.3" damping="1.5"/>
          <inertial pos="0.03 -0.02 0.01" quat="0.8 0.2 -0.3 0.4" mass="1.2"
                    diaginertia="0.02 0.015 0.01"/>
          <body name="wrist" pos="0 0.1 0.15" euler="0.3 -0.2 0.5">
            <joint name="h2" axis="0 1 0" pos="0.01 0 0.02" ref="0.3" range="-2 2"
                   damping="0.1" armature="0.02"/>
            <joint name="s3" type="slide" axis="0.2 0.1 1" range="-0.2 0.2"/>
            <inertial pos="0.01 0.02 0.06" mass="0.8"
                      fullinertia="0.006 0.005 0.004 0.0005 0.0003 -0.0004"/>
            <body name="tool" pos="0.05 0 0.1" quat="0.7 0 0.7 0">
              <inertial pos="0 0.01 0.02" mass="0.4" diaginertia="0.001 0.002 0.0015"/>
              <site name="ee" pos="0.02 0.03 0.04"/>
            </body>
          </body>
        </body>
        <body name="arm" pos="-0.1 0.05 0.2" quat="0.8 -0.3 0.2 0.1">
          <joint name="h4" axis="1 0 0" pos="0 0.03 0" ref="0.2" range="-2 2"/>
          <inertial pos="0 0.05 0.1" mass="1.5" fullinertia="0.02 0.018 0.006 0.001 0.0005 -0.002"/>
          <body name="forearm" pos="0 0 0.2">
            <joint name="h5" axis="0 0.6 0.8" range="-2 2"/>
            <inertial pos="0.01 0 0.08" mass="0.7" diaginertia="0.004 0.004 0.001"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="h0"/>
    <motor joint="s1"/>
    <motor joint="h2"/>
    <motor joint="s3"/>
    <motor joint="h4"/>
    <motor joint="h5"/>
  </actuator>
</mujoco>
)";

// A one-body arm: `joints` on the body, `motors` in the actuator section,
// `extra` at the end of the model.
std::string armXml(const std::string& joints, const std::string& motors,
                   const std::string& extra = "") {
  return R"(<mujoco><worldbody><body name="link" pos="0 0 0.1">)" + joints +
         R"(<geom type="capsule" size="0.05" fromto="0 0 0 0 0 0.3" mass="1"/>
    <site name="ee" pos="0 0 0.3"/></body></worldbody><actuator>)" +
         motors + "</actuator>" + extra + "</mujoco>";
}
const char* const kTwoHinges = R"(<joint name="j" axis="0 1 0"/><joint name="j2" axis="1 0 0"/>)";
const char* const kTwoMotors = R"(<motor joint="j" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="j2" ctrllimited="true" ctrlrange="-1 1"/>)";

std::string writeTemp(const std::string& tag, const std::string& xml) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("analytic_test_" + tag + "_" + std::to_string(getpid()) + ".xml");
  std::ofstream(path) << xml;
  return path.string();
}

// "iiwa14", "branched", or "branched_unforced": the branched model with
// gravity and passive forces (its damping) disabled by flags.
std::shared_ptr<const ArmModel> loadModel(const std::string& name) {
  if (name == "iiwa14")
    return ArmModel::load(std::string(MPC_SOURCE_DIR) + "/problems/models/iiwa14.xml");
  std::string xml = kBranchedXml;
  if (name == "branched_unforced") {
    const std::string option = R"(<option gravity="0.4 -0.3 -9.7"/>)";
    xml.replace(
        xml.find(option), option.size(),
        R"(<option gravity="0.4 -0.3 -9.7"><flag gravity="disable" passive="disable"/></option>)");
  }
  const std::string path = writeTemp(name, xml);
  auto model = ArmModel::load(path);
  std::filesystem::remove(path);
  return model;
}

// Absolute where the reference is zero (gravity terms of a model without gravity).
double relativeError(const Mat& value, const Mat& reference) {
  const double error = (value - reference).norm(), scale = reference.norm();
  return scale > 0 ? error / scale : error;
}

// MuJoCo's own answers, with the constraint solver off (free space).
class Mujoco {
 public:
  explicit Mujoco(const ArmModel& arm)
      : model_(mj_copyModel(nullptr, arm.mj())), site_(arm.eeSite()) {
    model_->opt.disableflags |= mjDSBL_CONSTRAINT;
    data_.reset(mj_makeData(model_.get()));
  }
  Vec qacc(const Vec& q, const Vec& v, const Vec& u) {
    forward(q, v, u);
    return Eigen::Map<const Vec>(data_->qacc, model_->nv);
  }
  Vec gravity(const Vec& q) {
    forward(q, Vec::Zero(model_->nv), Vec::Zero(model_->nv));
    return Eigen::Map<const Vec>(data_->qfrc_bias, model_->nv);
  }
  Eigen::Vector3d site(const Vec& q) {
    forward(q, Vec::Zero(model_->nv), Vec::Zero(model_->nv));
    return Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * site_);
  }

 private:
  void forward(const Vec& q, const Vec& v, const Vec& u) {
    const int n = model_->nv;
    Eigen::Map<Vec>(data_->qpos, n) = q;
    Eigen::Map<Vec>(data_->qvel, n) = v;
    Eigen::Map<Vec>(data_->qfrc_applied, n) = u;
    Eigen::Map<Vec>(data_->ctrl, model_->nu).setZero();
    mj_forward(model_.get(), data_.get());
  }
  MjModelPtr model_;
  MjDataPtr data_;
  int site_;
};

// States within the joint ranges, |v| <= 2, torques within the ctrlrange.
class Sampler {
 public:
  explicit Sampler(const ArmModel& arm, unsigned seed) : arm_(arm), rng_(seed) {}
  Vec q() {
    const mjModel* m = arm_.mj();
    Vec q(m->nv);
    for (int j = 0; j < m->njnt; ++j)
      q[m->jnt_dofadr[j]] = uniform(m->jnt_range[2 * j], m->jnt_range[2 * j + 1]);
    return q;
  }
  Vec v() {
    Vec v(arm_.nv());
    for (auto& x : v) x = uniform(-2, 2);
    return v;
  }
  Vec x() {
    Vec x(2 * arm_.nv());
    x << q(), v();
    return x;
  }
  Vec u() {
    Vec u(arm_.nv());
    for (int k = 0; k < u.size(); ++k) u[k] = uniform(arm_.torqueLower()[k], arm_.torqueUpper()[k]);
    return u;
  }

 private:
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  const ArmModel& arm_;
  std::mt19937 rng_;
};

class AnalyticModels : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    arm_ = loadModel(GetParam());
    provider_ = makeDynamicsProvider("analytic", arm_);
    data_ = test::eeData(*provider_);
    n_ = arm_->nv();
  }
  std::shared_ptr<const ArmModel> arm_;
  std::unique_ptr<DynamicsProvider> provider_;
  std::unique_ptr<DynamicsData> data_;
  int n_ = 0;
};

TEST_P(AnalyticModels, ForwardDynamicsMatchesMujoco) {
  EXPECT_EQ(provider_->name(), "analytic");
  Mujoco mujoco(*arm_);
  Sampler sample(*arm_, 1);
  const double dt = 0.01;
  for (int trial = 0; trial < 100; ++trial) {
    const Vec x = sample.x(), u = sample.u();
    const Vec q = x.head(n_), v = x.tail(n_);
    const Vec qacc = mujoco.qacc(q, v, u);
    provider_->calc(*data_, x, u, dt);
    const Vec a = (data_->x_next.tail(n_) - v) / dt;
    EXPECT_LE(relativeError(a, qacc), 1e-9) << "trial " << trial;
    // The step itself, compared as increments so that q does not swamp them.
    Vec step(2 * n_);
    step << dt * (v + dt * qacc), dt * qacc;
    EXPECT_LE(relativeError(data_->x_next - x, step), 1e-9) << "trial " << trial;
  }
}

TEST_P(AnalyticModels, GravityAndSiteMatchMujoco) {
  Mujoco mujoco(*arm_);
  Sampler sample(*arm_, 2);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec x = sample.x();
    const Vec q = x.head(n_);
    provider_->calc(*data_, x, sample.u(), 0.01);
    EXPECT_LE(relativeError(data_->gravity, mujoco.gravity(q)), 1e-9) << "trial " << trial;
    const Eigen::Vector3d site = mujoco.site(q);
    EXPECT_LE((data_->frame(0).pos - site).norm(), 1e-12) << "trial " << trial;
    provider_->kinematics(*data_, q, false);
    EXPECT_LE((data_->frame(0).pos - site).norm(), 1e-12) << "trial " << trial;
  }
}

// Fourth-order central difference of f along coordinate i of z. Plain central
// differences, at a step small enough for their h^2 error, are limited by
// roundoff to ~1e-6 relative error on the iiwa (its light distal links make
// the accelerations large and M ill-conditioned); this stencil reaches ~1e-9
// at h = 5e-4, so the check below can be tighter than 1e-6.
template <typename F>
Vec derivative(F f, Vec z, int i, double h) {
  const double z0 = z[i];
  const auto at = [&](double steps) {
    z[i] = z0 + steps * h;
    return Vec(f(z));
  };
  return (8 * (at(1) - at(-1)) - (at(2) - at(-2))) / (12 * h);
}

TEST_P(AnalyticModels, DerivativesMatchFiniteDifferences) {
  Sampler sample(*arm_, 3);
  const double dt = 0.05, h = 5e-4, tolerance = 1e-7;
  auto scratch = test::eeData(*provider_);
  for (int trial = 0; trial < 10; ++trial) {
    const Vec x = sample.x(), u = sample.u();
    provider_->calc(*scratch, x, u, dt);
    provider_->calcDiff(*data_, x, u, dt);
    // calcDiff's values come from the path that also prepares derivatives.
    EXPECT_LE(relativeError(data_->x_next, scratch->x_next), 1e-14);
    EXPECT_LE(relativeError(data_->gravity, scratch->gravity), 1e-14);
    EXPECT_LE((data_->frame(0).pos - scratch->frame(0).pos).norm(), 1e-14);

    const auto step = [&](const Vec& xx, const Vec& uu) {
      provider_->calc(*scratch, xx, uu, dt);
      return scratch->x_next;
    };
    const auto gravity = [&](const Vec& q) {
      Vec xx = x;
      xx.head(n_) = q;
      provider_->calc(*scratch, xx, u, dt);
      return scratch->gravity;
    };
    const auto site = [&](const Vec& q) {
      provider_->kinematics(*scratch, q, false);
      return Vec(scratch->frame(0).pos);
    };
    Mat fx(2 * n_, 2 * n_), fu(2 * n_, n_), gravity_dq(n_, n_), ee_jac(3, n_);
    for (int i = 0; i < 2 * n_; ++i)
      fx.col(i) = derivative([&](const Vec& xx) { return step(xx, u); }, x, i, h);
    for (int i = 0; i < n_; ++i) {
      fu.col(i) = derivative([&](const Vec& uu) { return step(x, uu); }, u, i, h);
      gravity_dq.col(i) = derivative(gravity, x.head(n_), i, h);
      ee_jac.col(i) = derivative(site, x.head(n_), i, h);
    }

    // Blocks less their identity parts, which would hide errors in the rest.
    const Mat I = Mat::Identity(n_, n_);
    const auto block = [&](const Mat& m, int r, int c) { return Mat(m.block(r, c, n_, n_)); };
    const Mat offsets[2][2] = {{I, dt * I}, {Mat::Zero(n_, n_), I}};
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        EXPECT_LE(relativeError(block(data_->fx, r * n_, c * n_) - offsets[r][c],
                                block(fx, r * n_, c * n_) - offsets[r][c]),
                  tolerance)
            << "trial " << trial << ", fx block (" << r << ", " << c << ")";
    EXPECT_LE(relativeError(data_->fu, fu), tolerance) << "trial " << trial;
    EXPECT_LE(relativeError(data_->gravity_dq, gravity_dq), tolerance) << "trial " << trial;
    EXPECT_LE(relativeError(data_->frame(0).jac, ee_jac), tolerance) << "trial " << trial;

    auto kin = test::eeData(*provider_);
    provider_->kinematics(*kin, x.head(n_), true);
    EXPECT_LE(relativeError(kin->frame(0).jac, data_->frame(0).jac), 1e-14) << "trial " << trial;
  }
}

Vec gaussian(std::mt19937& rng, int size) {
  std::normal_distribution<> normal;
  Vec v(size);
  for (auto& x : v) x = normal(rng);
  return v;
}

// vjp()'s products from the Jacobians calcDiff() forms, for one (x, u, dt).
struct Products {
  Vec x, u;
};
Products fromJacobians(const DynamicsData& d, const Vec& lambda, const Vec& rho) {
  const int n = static_cast<int>(rho.size());
  Products p{d.fx.transpose() * lambda, d.fu.transpose() * lambda};
  p.x.head(n) -= d.gravity_dq.transpose() * rho;
  return p;
}

// out_x less lambda's identity part (lq, dt lq + lv), which would hide errors
// in the rest, as the derivative test does with fx's blocks.
Vec withoutIdentity(const Vec& out_x, const Vec& lambda, double dt) {
  const int n = static_cast<int>(lambda.size()) / 2;
  Vec r = out_x;
  r.head(n) -= lambda.head(n);
  r.tail(n) -= dt * lambda.head(n) + lambda.tail(n);
  return r;
}

TEST_P(AnalyticModels, VectorJacobianProductsMatchTheJacobians) {
  Sampler sample(*arm_, 4);
  std::mt19937 rng(5);
  const double dt = 0.05, tolerance = 1e-10;
  auto reference = test::eeData(*provider_);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec x = sample.x(), u = sample.u();
    provider_->calcDiff(*reference, x, u, dt);
    const Vec lambda = gaussian(rng, 2 * n_), rho = gaussian(rng, n_);
    // Each adjoint alone, so that neither part's error can hide in the other's.
    const Vec zero_lambda = Vec::Zero(2 * n_), zero_rho = Vec::Zero(n_);
    for (const auto& [l, r] : {std::pair{lambda, zero_rho}, std::pair{zero_lambda, rho},
                               std::pair{lambda, rho}}) {
      auto data = test::eeData(*provider_);
      Vec out_x, out_u;
      provider_->vjp(*data, x, u, dt, l, r, out_x, out_u);
      const Products expected = fromJacobians(*reference, l, r);
      EXPECT_LE(relativeError(withoutIdentity(out_x, l, dt), withoutIdentity(expected.x, l, dt)),
                tolerance)
          << "trial " << trial;
      EXPECT_LE(relativeError(out_u, expected.u), tolerance) << "trial " << trial;
      EXPECT_LE(relativeError(data->x_next, reference->x_next), 1e-14) << "trial " << trial;
      EXPECT_LE(relativeError(data->gravity, reference->gravity), 1e-14) << "trial " << trial;
      EXPECT_LE((data->frame(0).pos - reference->frame(0).pos).norm(), 1e-14) << "trial " << trial;
      EXPECT_LE(relativeError(data->frame(0).jac, reference->frame(0).jac), 1e-14)
          << "trial " << trial;
    }
  }
}

// vjp() and ensureCalc() reuse what the data holds only when it was computed
// at exactly their (x, u, dt): each case below leaves the data at something
// else, which reused would give wrong products or values.
TEST_P(AnalyticModels, VectorJacobianProductsReuseOnlyWhatIsCurrent) {
  Sampler sample(*arm_, 6);
  std::mt19937 rng(7);
  const double dt = 0.05;
  const Vec x = sample.x(), u = sample.u(), other_x = sample.x(), other_u = sample.u();
  Vec changed_v = x;
  changed_v[2 * n_ - 1] += 0.1;
  const Vec lambda = gaussian(rng, 2 * n_), rho = gaussian(rng, n_);
  auto reference = test::eeData(*provider_);
  provider_->calcDiff(*reference, x, u, dt);
  const Products expected = fromJacobians(*reference, lambda, rho);

  const std::pair<const char*, std::function<void(DynamicsData&)>> before[] = {
      {"nothing", [](DynamicsData&) {}},
      {"calc at the point", [&](DynamicsData& d) { provider_->calc(d, x, u, dt); }},
      {"calc at another x", [&](DynamicsData& d) { provider_->calc(d, other_x, u, dt); }},
      {"calc at another v", [&](DynamicsData& d) { provider_->calc(d, changed_v, u, dt); }},
      {"calc at another u", [&](DynamicsData& d) { provider_->calc(d, x, other_u, dt); }},
      {"calc at another dt", [&](DynamicsData& d) { provider_->calc(d, x, u, 2 * dt); }},
      {"calc, then calcDiff at the point",
       [&](DynamicsData& d) {
         provider_->calc(d, x, u, dt);
         provider_->calcDiff(d, x, u, dt);
       }},
      {"kinematics after calc",
       [&](DynamicsData& d) {
         provider_->calc(d, x, u, dt);
         provider_->kinematics(d, other_x.head(n_), true);
       }},
      // Other adjoints: reusing the values must not reuse the last products.
      {"vjp at the point",
       [&](DynamicsData& d) {
         Vec ox, ou;
         provider_->vjp(d, x, u, dt, rho.replicate(2, 1), lambda.head(n_), ox, ou);
       }},
      {"vjp at another x",
       [&](DynamicsData& d) {
         Vec ox, ou;
         provider_->vjp(d, other_x, u, dt, lambda, rho, ox, ou);
       }},
  };
  for (const auto& [what, prepare] : before) {
    auto data = test::eeData(*provider_);
    prepare(*data);
    Vec out_x, out_u;
    provider_->vjp(*data, x, u, dt, lambda, rho, out_x, out_u);
    EXPECT_LE(relativeError(withoutIdentity(out_x, lambda, dt),
                            withoutIdentity(expected.x, lambda, dt)),
              1e-10)
        << "after " << what;
    EXPECT_LE(relativeError(out_u, expected.u), 1e-10) << "after " << what;
    EXPECT_LE(relativeError(data->x_next, reference->x_next), 1e-14) << "after " << what;
    EXPECT_LE(relativeError(data->gravity, reference->gravity), 1e-14) << "after " << what;
    EXPECT_LE((data->frame(0).pos - reference->frame(0).pos).norm(), 1e-14) << "after " << what;
    EXPECT_LE(relativeError(data->frame(0).jac, reference->frame(0).jac), 1e-14)
        << "after " << what;

    auto values = test::eeData(*provider_);
    prepare(*values);
    provider_->ensureCalc(*values, x, u, dt);
    EXPECT_LE(relativeError(values->x_next, reference->x_next), 1e-14) << "after " << what;
    EXPECT_LE(relativeError(values->gravity, reference->gravity), 1e-14) << "after " << what;
    EXPECT_LE((values->frame(0).pos - reference->frame(0).pos).norm(), 1e-14) << "after " << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, AnalyticModels,
                         ::testing::Values("iiwa14", "branched", "branched_unforced"),
                         [](const auto& info) { return info.param; });

// Loading `xml` as an arm and building the analytic provider on it throws E,
// whose message names the file and contains `what`.
template <typename E>
void expectRejected(const std::string& tag, const std::string& xml, const std::string& what) {
  const std::string path = writeTemp(tag, xml);
  try {
    AnalyticDynamics provider(ArmModel::load(path));
    ADD_FAILURE() << tag << ": accepted";
  } catch (const E& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
  std::filesystem::remove(path);
}

TEST(AnalyticRejects, WhatItDoesNotModel) {
  expectRejected<std::invalid_argument>(
      "stiffness",
      armXml(R"(<joint name="j" axis="0 1 0" stiffness="2"/><joint name="j2" axis="1 0 0"/>)",
             kTwoMotors),
      "joint 'j' has stiffness");
  expectRejected<std::invalid_argument>(
      "tendon",
      armXml(kTwoHinges, kTwoMotors,
             R"(<tendon><fixed name="t"><joint joint="j" coef="1"/></fixed></tendon>)"),
      "tendons ('t')");
  expectRejected<std::invalid_argument>(
      "equality",
      armXml(kTwoHinges, kTwoMotors, R"(<equality><joint joint1="j" joint2="j2"/></equality>)"),
      "equality constraints");
  expectRejected<std::invalid_argument>(
      "mocap",
      armXml(kTwoHinges, kTwoMotors,
             R"(<worldbody><body name="target" mocap="true"/></worldbody>)"),
      "body 'target' is a mocap body");
  expectRejected<std::invalid_argument>(
      "fluid", armXml(kTwoHinges, kTwoMotors, R"(<option density="1.2"/>)"), "fluid forces");
}

// Ball and free joints make nq != nv, which ArmModel::load already rejects, so
// they never reach the provider's own check.
TEST(AnalyticRejects, BallAndFreeJoints) {
  expectRejected<std::runtime_error>(
      "ball",
      armXml(R"(<joint name="j" type="ball"/>)",
             R"(<motor joint="j" ctrllimited="true" ctrlrange="-1 1"/>)"),
      "hinge and slide");
  expectRejected<std::runtime_error>(
      "free",
      armXml(R"(<freejoint name="j"/>)",
             R"(<motor joint="j" ctrllimited="true" ctrlrange="-1 1"/>)"),
      "hinge and slide");
}

}  // namespace
}  // namespace mpc
