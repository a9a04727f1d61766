#include <gtest/gtest.h>

#include "harness/app/config.h"
#include "harness_support.h"
#include "solvers/registry.h"

namespace mpc {
namespace {

using test::kCircle;
using test::kDisturbance;

TEST(Config, CircleJsonSpellsOutTheDefaults) {
  const nlohmann::json defaults = toJson(parseConfig(nlohmann::json::object(), ""));
  EXPECT_EQ(toJson(loadConfig(kCircle)), defaults);
  nlohmann::json disturbance_defaults =
      toJson(parseConfig(nlohmann::json{{"scenario", "disturbance"}}, ""));
  EXPECT_EQ(toJson(loadConfig(kDisturbance)), disturbance_defaults);
  EXPECT_EQ(disturbance_defaults["disturbance"]["pushes"].size(), 4u);
}

// circle.json once spelled out score_from_s and score_to_s, which froze them.
TEST(Config, ScoredWindowFollowsTheStartAndTheDuration) {
  const Config later = loadConfig(kCircle, {"task.start_s=3"});
  EXPECT_EQ(later.task.score_from_s, 3.0);
  EXPECT_EQ(later.task.score_to_s, 17.0);
  const Config shorter = loadConfig(kCircle, {"duration_s=1"});  // ends before the start
  EXPECT_EQ(shorter.task.score_from_s, 0.0);
  EXPECT_EQ(shorter.task.score_to_s, 1.0);
  const nlohmann::json resolved = toJson(shorter);
  EXPECT_EQ(resolved["task"]["score_from_s"], 0.0);
  EXPECT_EQ(resolved["task"]["score_to_s"], 1.0);
}

TEST(Config, TerminalWeightsFollowDtUnlessSet) {
  const Config c = loadConfig(kCircle, {"ocp.dt_s=0.02"});
  EXPECT_DOUBLE_EQ(*c.paper_weights->state_reg_terminal, 0.01 * 0.02);
  EXPECT_DOUBLE_EQ(*c.paper_weights->ee_reaching_terminal, 10 * 0.02);
  const Config set = loadConfig(kCircle, {"ocp.weights.state_reg_terminal=0.5"});
  EXPECT_EQ(*set.paper_weights->state_reg_terminal, 0.5);
  EXPECT_THROW(loadConfig(kCircle, {"ocp.weights.ee_reaching_terminal=-1"}), InputError);
  EXPECT_THROW(loadConfig(kCircle, {"task.schedule=node5"}), InputError);
}

TEST(Config, OrientationReferenceIsAUnitQuaternionWithinItsTolerance) {
  const Config c = loadConfig(kCircle, {"ocp.ee_orientation_ref=[0, 0.6, 0.8, 0.0000001]",
                                        "ocp.weights.ee_orientation=2"});
  ASSERT_TRUE(c.paper_weights->ee_orientation_ref);
  EXPECT_NEAR(c.paper_weights->ee_orientation_ref->norm(), 1, 1e-15);
  EXPECT_NEAR(c.paper_weights->ee_orientation_ref->x(), 0.6, 1e-7);
  EXPECT_EQ(c.paper_weights->ee_orientation, 2);
  EXPECT_EQ(c.ocp.costs.back().type(), "ee_orientation");
  EXPECT_EQ(toJson(c)["ocp"]["ee_orientation_ref"].size(), 4u);
  EXPECT_FALSE(loadConfig(kCircle).paper_weights->ee_orientation_ref);
  EXPECT_FALSE(toJson(loadConfig(kCircle))["ocp"].contains("ee_orientation_ref"));
  for (const char* bad : {"ocp.ee_orientation_ref=[1, 0.01, 0, 0]",
                          "ocp.ee_orientation_ref=[1, 0, 0]", "ocp.weights.ee_orientation=-1"}) {
    try {
      loadConfig(kCircle, {bad});
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
      EXPECT_NE(std::string(e.what()).find(" " + key + ": "), std::string::npos) << e.what();
    }
  }
}

TEST(Config, ARunIsNamedByWhatItRunsNotByItsScenario) {
  // The Panda's config says scenario "circle"; the run is a figure eight.
  const Config panda = loadConfig(std::string(MPC_SOURCE_DIR) + "/configs/panda.json",
                                  {"task.type=figure_eight"});
  EXPECT_EQ(panda.scenario, "circle");
  EXPECT_EQ(runLabel(panda), "panda figure_eight agd 8 it");
  const nlohmann::json id = runIdentity(panda);
  EXPECT_EQ(id["model"], "panda");
  EXPECT_EQ(id["task"], "figure_eight");
  EXPECT_EQ(id["pushes"], 0);
  EXPECT_EQ(id["constrained"], false);
  EXPECT_EQ(runLabel(loadConfig(kDisturbance, {"solver.name=ddp", "solver.budget.iterations=2"})),
            "iiwa14_authors circle ddp 2 it, 4 pushes");
  EXPECT_EQ(runLabel(loadConfig(kCircle, {"solver.budget.mode=wall_clock",
                                          "solver.budget.wall_us=500", "label=slow"})),
            "iiwa14_authors circle agd 500 us [slow]");
  EXPECT_EQ(runLabel(loadConfig(std::string(MPC_SOURCE_DIR) + "/configs/circle-wall.json",
                                {"solver.name=agd-al"})),
            "iiwa14_authors circle agd-al 8 it, constrained");
}

TEST(Config, ResolvedConfigParsesBackToItself) {
  const nlohmann::json resolved =
      toJson(loadConfig(kDisturbance, {"solver.budget.mode=wall_clock", "ocp.horizon=7"}));
  EXPECT_EQ(toJson(parseConfig(resolved, "/elsewhere")), resolved);
  EXPECT_EQ(resolved["solver"]["params"], makeSolver("agd")->parameters());
}

TEST(Config, ErrorsNameTheKeyPath) {
  auto message = [](const nlohmann::json& doc) {
    try {
      parseConfig(doc, "");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({{"ocp", {{"weights", {{"ee_trackin", 1}}}}}}),
            "ocp.weights.ee_trackin: unknown key");
  EXPECT_EQ(message({{"ocp", {{"dt_s", -1}}}}), "ocp.dt_s: must be in (0, 1] (got -1)");
  EXPECT_EQ(message({{"disturbance", {{"pushes", {{{"start_s", 1}}}}}}}),
            "disturbance.pushes: scenario 'circle' has no pushes (use scenario 'disturbance')");
  EXPECT_EQ(message({{"scenario", "disturbance"},
                     {"duration_s", 3},
                     {"disturbance", {{"pushes", {{{"start_s", 1}, {"force_n", {1, 2}}}}}}}}),
            "disturbance.pushes[0].force_n: must be an array of 3 numbers (got [1,2])");
}

TEST(Config, TheScoredWindowMustHoldACycleAsTheMetricsCountThem) {
  // One cycle (t = 2.000 s), though 2.001 - 2.0 < 0.001 in doubles.
  EXPECT_NO_THROW(parseConfig({{"task", {{"score_from_s", 2.0}, {"score_to_s", 2.001}}}}, ""));
  // 2001 cycles, the last at 2.000 s: a window from 2.0001 s holds none.
  try {
    parseConfig({{"duration_s", 2.0014}, {"task", {{"score_from_s", 2.0001}}}}, "");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("task.score_to_s: the scored window from 2.0001 s holds "
                                         "no control cycle"),
              std::string::npos)
        << e.what();
  }
}

TEST(Config, OverridesTakeJsonOrBareStrings) {
  nlohmann::json doc = {{"solver", {{"name", "agd"}}}};
  EXPECT_EQ(applyOverride(doc, "solver.name=ddp"), "solver.name");
  EXPECT_EQ(doc["solver"]["name"], "ddp");
  applyOverride(doc, "solver.name=\"gd\"");
  EXPECT_EQ(doc["solver"]["name"], "gd");
  applyOverride(doc, "task.center_m=[0.5,0,0.3]");
  EXPECT_EQ(doc["task"]["center_m"], nlohmann::json({0.5, 0, 0.3}));
  applyOverride(doc, "solver.budget.iterations=4");
  EXPECT_TRUE(doc["solver"]["budget"]["iterations"].is_number_integer());
  EXPECT_THROW(applyOverride(doc, "solver.name.x=1"), InputError);
  EXPECT_THROW(applyOverride(doc, "solver..name=1"), InputError);
}

// A list's entry by index, as the errors' key paths spell it: it must exist.
TEST(Config, OverridesReachIntoListEntries) {
  nlohmann::json doc = {{"ocp", {{"costs", {{{"type", "ee_position"}, {"weight", 30}}}}}}};
  EXPECT_EQ(applyOverride(doc, "ocp.costs[0].weight=300"), "ocp.costs[0].weight");
  EXPECT_EQ(doc["ocp"]["costs"][0]["weight"], 300);
  const auto error = [&](const std::string& assignment) {
    try {
      applyOverride(doc, assignment);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("ocp.costs[1].weight=3"),
            "--set ocp.costs[1].weight: ocp.costs has 1 entries (no [1])");
  EXPECT_EQ(error("ocp[0]=3"), "--set ocp[0]: ocp is not a list");
  for (const char* bad : {"ocp.costs[].weight=1", "ocp.costs[x]=1", "ocp.costs[0=1", "[0]=1",
                          "ocp.costs[0]x=1", "ocp.=1"})
    EXPECT_NE(error(bad).find("expected key.path=value"), std::string::npos) << bad;
}

}  // namespace
}  // namespace mpc
