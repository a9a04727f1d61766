#include "problems/control_bounds.h"

#include <gtest/gtest.h>

#include "harness/app/config.h"
#include "harness/loop/metrics.h"
#include "harness_support.h"

namespace mpc {
namespace {

using test::kCircle;

std::string inputError(const std::vector<std::string>& overrides) {
  try {
    loadConfig(kCircle, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ControlBounds, TheConfigTakesTheCtrlrangeOrPerJointLimits) {
  EXPECT_FALSE(loadConfig(kCircle).ocp.control_bounds.enabled());
  const Config ctrlrange = loadConfig(kCircle, {"constraints.torque.enabled=true"});
  const Assembly a = assemble(ctrlrange);
  EXPECT_EQ(ctrlrange.ocp.control_bounds.lower, a.arm->torqueLower());
  EXPECT_EQ(ctrlrange.ocp.control_bounds.upper, a.arm->torqueUpper());
  const Config own = loadConfig(
      kCircle, {"constraints.torque.enabled=true",
                "constraints.torque.limits_nm=[100, [-50, 60], 30, 30, 20, 10, [0, 5]]"});
  Vec lower(7), upper(7);
  lower << -100, -50, -30, -30, -20, -10, 0;
  upper << 100, 60, 30, 30, 20, 10, 5;
  EXPECT_EQ(own.ocp.control_bounds.lower, lower);
  EXPECT_EQ(own.ocp.control_bounds.upper, upper);
  // Off, the limits are checked but the OCP has no bounds.
  EXPECT_FALSE(loadConfig(kCircle, {"constraints.torque.limits_nm=[1,1,1,1,1,1,1]"})
                   .ocp.control_bounds.enabled());
  const nlohmann::json resolved = toJson(own);
  EXPECT_EQ(toJson(parseConfig(resolved, "/elsewhere")), resolved);
}

TEST(ControlBounds, BadLimitsNameTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"[1, 2]", "constraints.torque.limits_nm: must be an array of 7"},
      {"[1,1,1,[3,2],1,1,1]", "constraints.torque.limits_nm[3]: needs lower <= upper"},
      {"[1,1,1,1,-1,1,1]", "constraints.torque.limits_nm[4]: must be > 0"},
      {"[1,1,1,1,1,1,\"x\"]", "constraints.torque.limits_nm[6]: must be a number"},
      {"[1,1,1,1,1,1,[1,2,3]]", "constraints.torque.limits_nm[6]: must be a number"},
  };
  for (const auto& [limits, message] : cases)
    EXPECT_NE(inputError({"constraints.torque.enabled=true",
                          std::string("constraints.torque.limits_nm=") + limits})
                  .find(message),
              std::string::npos)
        << limits;
  EXPECT_NE(inputError({"constraints.torque.enabled=1"}).find("constraints.torque.enabled"),
            std::string::npos);
  EXPECT_NE(inputError({"constraints.torq.enabled=true"}).find("constraints.torq"),
            std::string::npos);
}

TEST(ControlBounds, TheOcpRejectsBoundsOfTheWrongSizeOrOrder) {
  EXPECT_THROW(checkControlBounds({Vec::Zero(6), Vec::Zero(6)}, 7), std::invalid_argument);
  EXPECT_THROW(checkControlBounds({Vec::Ones(7), Vec::Zero(7)}, 7), std::invalid_argument);
  EXPECT_THROW(checkControlBounds({Vec::Constant(7, -INFINITY), Vec::Zero(7)}, 7),
               std::invalid_argument);
  EXPECT_NO_THROW(checkControlBounds({}, 7));
}

TEST(ControlBounds, ViolationClampAndProjectedGradient) {
  const ControlBounds b{Vec::Constant(2, -1), Vec::Constant(2, 2)};
  Vec u(2);
  u << -1.5, 3.0;
  EXPECT_DOUBLE_EQ(boundViolation(b, u), 1.0);
  EXPECT_EQ(boundViolation(unbounded(), u), 0);
  clampToBounds(b, u);
  EXPECT_EQ(u, Vec((Vec(2) << -1, 2).finished()));
  EXPECT_EQ(boundViolation(b, u), 0);
  // At the lower bound a positive gradient (descent leaves the box) counts 0,
  // a negative one counts; at the upper bound the other way round.
  const std::vector<Vec> us = {u};
  EXPECT_DOUBLE_EQ(projectedGradientNorm(b, us, {Vec((Vec(2) << 3, -4).finished())}), 0);
  EXPECT_DOUBLE_EQ(projectedGradientNorm(b, us, {Vec((Vec(2) << -3, 4).finished())}), 5);
  EXPECT_DOUBLE_EQ(projectedGradientNorm(unbounded(), us, {Vec((Vec(2) << 3, -4).finished())}),
                   5);
}

TEST(ControlBounds, ViolationMetricsOverTheScoredCycles) {
  const nlohmann::json m = violationMetrics({0, 5e-5, 2e-4, 0.5}, 1e-3);
  EXPECT_DOUBLE_EQ(m["max_violation"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(m["violation_integral"].get<double>(), (5e-5 + 2e-4 + 0.5) * 1e-3);
  EXPECT_DOUBLE_EQ(m["violating_fraction"].get<double>(), 0.5);
  EXPECT_TRUE(violationMetrics({}, 1e-3)["max_violation"].is_null());
}

}  // namespace
}  // namespace mpc
