// The plant's perturbations (harness/loop/plant.h, configs/README.md "plant"):
// each does what it says, the defaults do nothing, and the noise is seeded.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "harness/loop/closed_loop.h"
#include "harness/loop/plant.h"
#include "harness_support.h"

namespace mpc {
namespace {

using test::kCircle;
using test::runAssembled;
using test::shortCircle;

// g(q): the torque that holds model still at q (MuJoCo's bias force at v = 0).
Vec holdingTorque(const ArmModel& arm, const Vec& q) {
  MjDataPtr d = arm.makeData();
  mju_copy(d->qpos, q.data(), arm.nv());
  mj_forward(arm.mj(), d.get());
  return Eigen::Map<const Vec>(d->qfrc_bias, arm.nv());
}

Mat massMatrix(const ArmModel& arm, const Vec& q) {
  MjDataPtr d = arm.makeData();
  mju_copy(d->qpos, q.data(), arm.nv());
  mj_forward(arm.mj(), d.get());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> full(arm.nv(), arm.nv());
  mj_fullM(arm.mj(), full.data(), d->qM);
  return full;
}

const char* const kPayload[] = {"plant.payload_kg=2.5", "plant.payload_offset_m=[0.05,-0.02,0.1]"};

TEST(Plant, DefaultsLeaveThePlantTheOcpsOwnModel) {
  const Config c = loadConfig(kCircle);
  const Assembly a = assemble(c);
  EXPECT_EQ(a.plant_arm, a.arm);
  EXPECT_EQ(c.plant.model, c.model);
  const nlohmann::json plant = toJson(c)["plant"];
  EXPECT_EQ(plant["payload_kg"], 0.0);
  EXPECT_EQ(plant["damping"], nlohmann::json(std::vector<double>(7, 0.0)));
  EXPECT_EQ(plant["torque_delay_cycles"], 0);
}

TEST(Plant, PayloadAddsItsWeightTimesItsLeverArmToTheGravityTorqueAtRest) {
  const Config c = loadConfig(kCircle, {kPayload[0], kPayload[1]});
  const Assembly a = assemble(c);
  const ArmModel& plant = *a.plant_arm;
  const Vec q = c.initial_q;
  const Vec difference = holdingTorque(plant, q) - holdingTorque(*a.arm, q);

  // The point's world position and each joint's axis and anchor at q.
  MjDataPtr d = plant.makeData();
  mju_copy(d->qpos, q.data(), plant.nv());
  mj_forward(plant.mj(), d.get());
  const int body = plant.mj()->site_bodyid[plant.eeSite()];
  EXPECT_EQ(std::string(mj_id2name(plant.mj(), mjOBJ_BODY, body)), "link7");
  const Eigen::Vector3d offset(0.05, -0.02, 0.1);
  const Eigen::Vector3d point =
      Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body) +
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body) * offset;
  // Holding a weight m g at lever arm r about axis a takes m g a . (r x e_z).
  const double weight_n = 2.5 * 9.81;
  for (int j = 0; j < plant.nv(); ++j) {
    const Eigen::Vector3d axis = Eigen::Map<const Eigen::Vector3d>(d->xaxis + 3 * j);
    const Eigen::Vector3d lever = point - Eigen::Map<const Eigen::Vector3d>(d->xanchor + 3 * j);
    EXPECT_NEAR(difference[j], weight_n * axis.dot(lever.cross(Eigen::Vector3d::UnitZ())), 1e-9)
        << "joint " << j;
  }
  // Joint 2 (a horizontal axis through the shoulder) by hand: the torque is
  // the weight times the horizontal distance perpendicular to its axis.
  const Eigen::Vector3d axis2 = Eigen::Map<const Eigen::Vector3d>(d->xaxis + 3);
  const Eigen::Vector3d lever2 = point - Eigen::Map<const Eigen::Vector3d>(d->xanchor + 3);
  ASSERT_NEAR(axis2.z(), 0, 1e-6);
  const Eigen::Vector3d perpendicular = Eigen::Vector3d::UnitZ().cross(axis2);
  EXPECT_NEAR(std::abs(difference[1]), weight_n * std::abs(lever2.dot(perpendicular)), 1e-9);
  EXPECT_GT(std::abs(difference[1]), 1.0);  // a lever arm of several cm
}

TEST(Plant, PayloadAddsAPointMassesInertiaAndTheOcpKeepsItsOwn) {
  const Config c = loadConfig(kCircle, {kPayload[0], kPayload[1]});
  const Assembly a = assemble(c);
  const ArmModel& plant = *a.plant_arm;
  const Vec q = c.initial_q;
  // A point mass m at p adds m Jp^T Jp to the joint-space inertia.
  MjDataPtr d = plant.makeData();
  mju_copy(d->qpos, q.data(), plant.nv());
  mj_forward(plant.mj(), d.get());
  const int body = plant.mj()->site_bodyid[plant.eeSite()];
  Eigen::Vector3d point = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body) +
                          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
                              d->xmat + 9 * body) *
                              Eigen::Vector3d(0.05, -0.02, 0.1);
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jp(3, plant.nv());
  mj_jac(plant.mj(), d.get(), jp.data(), nullptr, point.data(), body);
  const Mat added = massMatrix(plant, q) - massMatrix(*a.arm, q);
  // To the rounding of the new principal axes (mju_eig3's iterations).
  EXPECT_LT((added - 2.5 * jp.transpose() * jp).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_DOUBLE_EQ(plant.mj()->body_subtreemass[0], a.arm->mj()->body_subtreemass[0] + 2.5);
  EXPECT_EQ(a.arm->mj()->body_mass[body], assemble(loadConfig(kCircle)).arm->mj()->body_mass[body]);
}

TEST(Plant, FrictionDampingAndArmatureAreAddedInThePlantOnly) {
  const Config c = loadConfig(kCircle, {"plant.frictionloss=0.5", "plant.damping=[1,2,3,4,5,6,7]",
                                        "plant.armature=0.1"});
  const Assembly a = assemble(c);
  const mjModel *plant = a.plant_arm->mj(), *ocp = a.arm->mj();
  for (int k = 0; k < 7; ++k) {
    EXPECT_EQ(plant->dof_frictionloss[k], ocp->dof_frictionloss[k] + 0.5);
    EXPECT_EQ(plant->dof_damping[k], ocp->dof_damping[k] + k + 1);
    EXPECT_EQ(plant->dof_armature[k], ocp->dof_armature[k] + 0.1);
    EXPECT_EQ(ocp->dof_damping[k], 0);  // the authors' model sets none
  }
}

TEST(Plant, OcpMassScaleScalesTheOcpsGravityTorqueWhileThePlantKeepsTheTrueOne) {
  const Config c = loadConfig(kCircle, {"plant.ocp_mass_scale=1.2"});
  const Assembly a = assemble(c), truth = assemble(loadConfig(kCircle));
  const Vec g_plant = holdingTorque(*a.plant_arm, c.initial_q);
  EXPECT_EQ(g_plant, holdingTorque(*truth.arm, c.initial_q));
  EXPECT_LT((holdingTorque(*a.arm, c.initial_q) - 1.2 * g_plant).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(&a.dynamics->model(), a.arm.get());
}

TEST(Plant, PlantModelIsItsOwnFileUnderTheOcpsModel) {
  const Config c = loadConfig(kCircle, {"plant.model=../problems/models/iiwa14.xml"});
  const Assembly a = assemble(c);
  EXPECT_NE(a.plant_arm->path().find("iiwa14.xml"), std::string::npos);
  EXPECT_NE(a.arm->path().find("iiwa14_authors.xml"), std::string::npos);
  EXPECT_NE(a.plant_arm->mj()->body_mass[7], a.arm->mj()->body_mass[7]);
  EXPECT_EQ(toJson(c)["plant"]["model"], a.plant_arm->path());
  const RunResult run =
      runAssembled(shortCircle(0.3, {"plant.model=../problems/models/iiwa14.xml"}));
  EXPECT_EQ(run.metrics["status"], "ok");
}

// The plant replaces the OCP's model joint for joint: another arm is refused at
// load time, naming the key and both dof counts.
TEST(Plant, PlantModelWithOtherDofsIsRefusedNamingTheKey) {
  try {
    loadConfig(kCircle, {"plant.model=../problems/models/ur5e.xml"});
    FAIL() << "a 6-dof plant under the 7-dof OCP loaded";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("--set plant.model: "), std::string::npos) << message;
    EXPECT_NE(message.find("ur5e.xml has 6 dofs"), std::string::npos) << message;
    EXPECT_NE(message.find("iiwa14_authors.xml 7"), std::string::npos) << message;
  }
}

TEST(Plant, TimestepRetimesThePlantAndTheOcpsModelAndKeepsTheOcpsDtAndHorizon) {
  const Config c = loadConfig(kCircle, {"plant.timestep_s=0.00025", "plant.payload_kg=1"});
  const Assembly a = assemble(c);
  EXPECT_EQ(a.plant_arm->mj()->opt.timestep, 0.00025);
  EXPECT_EQ(a.arm->mj()->opt.timestep, 0.00025);
  EXPECT_EQ(c.ocp.dt_s, 0.04);
  EXPECT_EQ(c.ocp.horizon, 5);
  EXPECT_EQ(loadConfig(kCircle).plant.timestep_s, 0.001);  // the model's own by default
  const RunResult run = runAssembled(shortCircle(0.05, {"plant.timestep_s=0.0005"}));
  EXPECT_EQ(run.metrics["status"], "ok");
  EXPECT_EQ(run.metrics["cycles"], 100);
  EXPECT_EQ(run.metrics["plant_timestep_s"], 0.0005);
  EXPECT_EQ(run.metrics["budget"]["deadline_us"], 500);
}

TEST(Plant, ResolvedPlantParsesBackToItself) {
  const nlohmann::json resolved =
      toJson(loadConfig(kCircle, {kPayload[0], kPayload[1], "plant.damping=0.3",
                                  "plant.torque_delay_cycles=2", "plant.seed=7",
                                  "plant.timestep_s=0.0005"}));
  EXPECT_EQ(toJson(parseConfig(resolved, "/elsewhere")), resolved);
}

TEST(DelayLine, ReturnsTheValuePushedDelayPushesBefore) {
  const Vec fill = Vec::Constant(2, -1);
  DelayLine none(0, fill), three(3, fill);
  for (int i = 0; i < 10; ++i) {
    const Vec value = Vec::Constant(2, i);
    EXPECT_EQ(none.push(value), value);
    EXPECT_EQ(three.push(value), i < 3 ? fill : Vec::Constant(2, i - 3)) << i;
  }
}

PlantConfig noisy(int seed) {
  PlantConfig p;
  p.q_noise_std = 0.01;
  p.v_noise_std = 0.1;
  p.torque_noise_std = 1.0;
  p.seed = seed;
  return p;
}

TEST(Sensor, SeededNoiseIsReproducibleAndAnotherSeedDiffers) {
  const Vec x = Vec::LinSpaced(14, 0, 1);
  Sensor a(noisy(1), x), b(noisy(1), x), other(noisy(2), x), exact(PlantConfig{}, x);
  for (int i = 0; i < 5; ++i) {
    const Vec measured = a.measure(x);
    EXPECT_EQ(measured, b.measure(x));
    EXPECT_NE(measured, other.measure(x));
    EXPECT_EQ(exact.measure(x), x);
    // q and v get their own scales.
    EXPECT_LT((measured - x).head(7).cwiseAbs().maxCoeff(), 0.01 * 6);
    EXPECT_GT((measured - x).tail(7).cwiseAbs().maxCoeff(), 0.01 * 6);
  }
}

TEST(Sensor, MeasuresTheStateOfDelayCyclesBeforeFromTheInitialStateOn) {
  PlantConfig p;
  p.measurement_delay_cycles = 2;
  const Vec x0 = Vec::Zero(4);
  Sensor sensor(p, x0);
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(sensor.measure(Vec::Constant(4, i + 1)), i < 2 ? x0 : Vec::Constant(4, i - 1));
}

TEST(Actuator, NoiseIsSeededAndTheSumStaysInsideTheLimits) {
  const Vec lower = Vec::Constant(3, -1), upper = Vec::Constant(3, 1);
  Actuator a(noisy(3), Vec::Zero(3), lower, upper), b(noisy(3), Vec::Zero(3), lower, upper);
  Actuator other(noisy(4), Vec::Zero(3), lower, upper);
  bool clamped = false, differs = false;
  for (int i = 0; i < 50; ++i) {
    const Vec command = Vec::Constant(3, 0.9);
    const Vec applied = a.apply(command);
    EXPECT_EQ(applied, b.apply(command));
    differs = differs || applied != other.apply(command);
    EXPECT_LE(applied.cwiseAbs().maxCoeff(), 1.0);
    clamped = clamped || applied.maxCoeff() == 1.0;
  }
  EXPECT_TRUE(differs);
  EXPECT_TRUE(clamped);  // noise of 1 N m on 0.9 N m crosses the limit of 1
}

// With the measurement delayed past the run's end the solver sees x0 in every
// cycle, so its commands are the same whatever the plant does: a torque delay
// of d must then apply exactly the undelayed run's torques d cycles later.
TEST(Plant, TorqueDelayAppliesTheUndelayedTorquesDCyclesLater) {
  const std::vector<std::string> blind = {"plant.measurement_delay_cycles=400"};
  std::vector<std::string> delayed = blind;
  delayed.push_back("plant.torque_delay_cycles=3");
  const RunResult now = runAssembled(shortCircle(0.3, blind));
  const RunResult later = runAssembled(shortCircle(0.3, delayed));
  ASSERT_EQ(now.metrics["status"], "ok");
  ASSERT_EQ(later.metrics["status"], "ok");
  ASSERT_EQ(now.cycles.size(), 300u);
  ASSERT_EQ(later.cycles.size(), 300u);
  ASSERT_EQ(later.torques_nm.size(), 300u * 7);
  auto torque = [](const RunResult& run, size_t cycle) {
    return Eigen::Map<const Vec>(run.torques_nm.data() + 7 * cycle, 7);
  };
  for (size_t i = 3; i < 300; ++i)
    ASSERT_EQ(torque(later, i), torque(now, i - 3)) << "cycle " << i;
  // Before the first command lands, the one from before the loop.
  EXPECT_EQ(torque(later, 0), torque(later, 2));
  EXPECT_NE(torque(later, 0), torque(now, 0));
  // And the plant's path differs: the delay acts on it.
  EXPECT_NE(later.cycles[299].ee_m, now.cycles[299].ee_m);
}

TEST(Plant, SeededNoiseRunsAreReproducibleAndTheSeedMatters) {
  auto run = [](int seed) {
    return runAssembled(shortCircle(0.3, {"plant.q_noise_std=0.001", "plant.v_noise_std=0.01",
                                           "plant.torque_noise_std=0.5",
                                           "plant.seed=" + std::to_string(seed)}));
  };
  const RunResult a = run(1), b = run(1), c = run(2);
  const RunResult exact = runAssembled(shortCircle(0.3));
  ASSERT_EQ(a.cycles.size(), 300u);
  ASSERT_EQ(c.cycles.size(), 300u);
  EXPECT_EQ(a.metrics["tracking_error_mm"], b.metrics["tracking_error_mm"]);
  EXPECT_EQ(a.metrics["running_cost"], b.metrics["running_cost"]);
  for (size_t i = 0; i < a.cycles.size(); ++i) ASSERT_EQ(a.cycles[i].ee_m, b.cycles[i].ee_m);
  EXPECT_NE(a.cycles.back().ee_m, c.cycles.back().ee_m);
  EXPECT_NE(a.cycles.back().ee_m, exact.cycles.back().ee_m);
}

TEST(Plant, PerDofValuesTakeOneNumberOrOnePerDofAndNameTheirKey) {
  EXPECT_EQ(loadConfig(kCircle, {"plant.damping=2"}).plant.damping, Vec::Constant(7, 2));
  auto message = [](const std::string& assignment) {
    try {
      loadConfig(kCircle, {assignment});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("plant.armature=[0,0,0,-1,0,0,0]")
                .find("--set plant.armature[3]: must be >= 0"),
            std::string::npos);
  EXPECT_NE(message("plant.damping=\"high\"").find("plant.damping: must be a number or an array"),
            std::string::npos);
  EXPECT_NE(message("plant.ocp_mass_scale=0").find("plant.ocp_mass_scale: must be in (0, 100]"),
            std::string::npos);
  EXPECT_NE(message("plant.seed=-1").find("plant.seed: must be an integer"), std::string::npos);
  EXPECT_NE(message("plant.timestep_s=0").find("plant.timestep_s: must be in [1e-05, 0.1]"),
            std::string::npos);
  EXPECT_NE(message("plant.model=nowhere.xml").find("plant.model: model file"), std::string::npos);
  EXPECT_NE(message("plant.payload_offset_m=[0,0,11]").find("plant.payload_offset_m[2]"),
            std::string::npos);
}

}  // namespace
}  // namespace mpc
