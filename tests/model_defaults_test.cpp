// The models' defaults files (problems/models/NAME.json, configs/README.md
// "Model defaults") and the task keys as the config loader reads them: the
// iiwa's defaults are the paper's, every other model's state weights follow
// the documented chain rule, every model's default task of every type loads,
// the user's keys win, and bad task keys or defaults files name the key or
// the file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "harness/app/config.h"
#include "harness/app/model_defaults.h"
#include "harness/loop/tasks/circle.h"
#include "harness/loop/tasks/registry.h"
#include "harness_support.h"

namespace mpc {
namespace {

namespace fs = std::filesystem;
const std::string kModels = std::string(MPC_SOURCE_DIR) + "/problems/models/";
const std::string kConfigs = std::string(MPC_SOURCE_DIR) + "/configs/";

// What loading the config (as a document in configs/) says, or "no error".
std::string error(const nlohmann::json& doc) {
  try {
    parseConfig(doc, kConfigs);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

nlohmann::json model(const std::string& name) {
  return {{"model", "../problems/models/" + name + ".xml"}};
}

TEST(ModelDefaults, EveryModelHasADefaultsFile) {
  for (const auto& entry : fs::directory_iterator(kModels)) {
    if (entry.path().extension() != ".xml") continue;
    EXPECT_TRUE(fs::is_regular_file(modelDefaultsPath(entry.path().string()))) << entry.path();
  }
}

TEST(ModelDefaults, TheIiwasAreThePapersExactly) {
  for (const char* name : {"iiwa14_authors", "iiwa14"}) {
    const Config c = parseConfig(model(name), kConfigs);
    EXPECT_EQ(c.initial_q, paperInitialConfiguration()) << name;
    EXPECT_EQ(c.ocp.x_ref.head(7), paperInitialConfiguration()) << name;
    EXPECT_EQ(c.paper_weights->state_w, paperStateWeights()) << name;
    EXPECT_EQ(c.paper_weights->torque_w, Vec::Ones(7)) << name;
    EXPECT_EQ(c.disturbance.body, "link7") << name;
    EXPECT_EQ(c.task.type, "circle") << name;
    for (double s = 0; s < 4; s += 0.1) {
      const double phase = 2.0 * s;
      EXPECT_EQ(c.task.motion->position(s),
                Eigen::Vector3d(0.6, 0.15 * std::sin(phase), 0.155 + 0.15 * (1 - std::cos(phase))))
          << name << " s = " << s;
    }
  }
  // The default model is the authors' and configs/circle.json spells its defaults out.
  EXPECT_EQ(toJson(parseConfig(nlohmann::json::object(), "")), toJson(loadConfig(test::kCircle)));
}

// configs/README.md: joint i of n takes the iiwa's position weight of joint
// round(6 i / (n - 1)), (20, 20, 20, 10, 10, 10, 10), every velocity weight 2.
TEST(ModelDefaults, StateWeightsFollowTheChainRule) {
  const double iiwa[] = {20, 20, 20, 10, 10, 10, 10};
  for (const char* name : {"iiwa14_authors", "iiwa14", "panda", "ur5e"}) {
    const Config c = parseConfig(model(name), kConfigs);
    const int n = static_cast<int>(c.initial_q.size());
    Vec rule(2 * n);
    for (int i = 0; i < n; ++i) {
      rule[i] = iiwa[static_cast<int>(std::lround(6.0 * i / (n - 1)))];
      rule[n + i] = 2;
    }
    EXPECT_EQ(c.paper_weights->state_w, rule) << name;
    EXPECT_EQ(c.paper_weights->torque_w, Vec::Ones(n)) << name;
  }
}

TEST(ModelDefaults, EveryModelLoadsEachTaskTypeItHasADefaultFor) {
  for (const char* name : {"iiwa14_authors", "iiwa14", "panda", "ur5e"})
    for (const char* type : {"circle", "figure_eight", "waypoints"}) {
      nlohmann::json doc = model(name);
      doc["task"] = {{"type", type}};
      const Config c = parseConfig(doc, kConfigs);
      EXPECT_EQ(c.task.type, type);
      // The resolved config, task keys and all, parses back to itself.
      const nlohmann::json resolved = toJson(c);
      EXPECT_EQ(toJson(parseConfig(resolved, "")), resolved) << name << " " << type;
    }
}

TEST(ModelDefaults, TheConfigsKeysWin) {
  nlohmann::json doc = model("panda");
  doc["initial_q"] = {0, 0, 0, -1, 0, 1, 0};
  doc["task"] = {{"radius_m", 0.05}};
  doc["disturbance"] = {{"body", "link6"}};
  const Config c = parseConfig(doc, kConfigs);
  EXPECT_EQ(c.initial_q[3], -1);
  EXPECT_EQ(c.disturbance.body, "link6");
  const nlohmann::json task = toJson(c)["task"];
  EXPECT_EQ(task["radius_m"], 0.05);
  EXPECT_EQ(task["center_m"], nlohmann::json({0.45, 0.0, 0.4}));  // the Panda's, kept
}

TEST(ModelDefaults, AModelWithoutDefaultsNeedsItsInitialConfiguration) {
  const fs::path dir = fs::path(::testing::TempDir()) / "model_defaults_test";
  fs::create_directories(dir);
  fs::remove(dir / "arm.json");
  fs::copy_file(kModels + "ur5e.xml", dir / "arm.xml", fs::copy_options::overwrite_existing);
  const nlohmann::json doc = {{"model", (dir / "arm.xml").string()}};
  const std::string none = ": required: no default for the model " + (dir / "arm.xml").string();
  EXPECT_NE(error(doc).find("initial_q" + none), std::string::npos) << error(doc);
  nlohmann::json given = doc;
  given["initial_q"] = {0, -1.5, 1.5, -1.5, -1.5, 0};
  EXPECT_NE(error(given).find("ocp.weights.state_w" + none), std::string::npos) << error(given);
  given["ocp"]["weights"]["state_w"] = std::vector<double>(12, 1.0);
  EXPECT_NE(error(given).find("task.center_m: required"), std::string::npos) << error(given);
  given["task"]["center_m"] = {0.5, 0.1, 0.4};
  const Config c = parseConfig(given, "");
  // Without a default body the pushes act on the tracked site's.
  EXPECT_EQ(c.disturbance.body, "wrist_3_link");

  // A defaults file with a key it may not hold names the file and the key.
  std::ofstream(dir / "arm.json") << R"({"initial_q": [0, 0, 0, 0, 0, 0], "solver": {}})";
  EXPECT_NE(error(doc).find((dir / "arm.json").string() + ": solver: not a key of a model's "
                                                          "defaults"),
            std::string::npos)
      << error(doc);
  std::ofstream(dir / "arm.json") << R"({"tasks": {"spiral": {}}})";
  EXPECT_NE(error(doc).find((dir / "arm.json").string() + ": tasks.spiral: not a task type"),
            std::string::npos)
      << error(doc);
  std::ofstream(dir / "arm.json") << "{\"initial_q\": [0, 0,";
  EXPECT_NE(error(doc).find((dir / "arm.json").string() + ": malformed JSON"), std::string::npos)
      << error(doc);
}

TEST(TaskKeys, BadValuesNameTheKey) {
  auto with = [](const nlohmann::json& task) {
    nlohmann::json doc = model("panda");
    doc["task"] = task;
    return error(doc);
  };
  EXPECT_EQ(with({{"type", "spiral"}}),
            "task.type: unknown task type 'spiral' (valid: " + taskTypes().joinedNames() + ")");
  EXPECT_EQ(with({{"normal", {0, 0, 0}}}), "task.normal: must be a non-zero, finite vector");
  EXPECT_EQ(with({{"radius_m", -1}}), "task.radius_m: must be in [0, 10] (got -1)");
  // A key of another type is not one of this type's.
  EXPECT_EQ(with({{"type", "figure_eight"}, {"radius_m", 0.1}}), "task.radius_m: unknown key");
  EXPECT_EQ(with({{"type", "figure_eight"}, {"period_s", 0}}),
            "task.period_s: must be in (0, 3600] (got 0)");
  EXPECT_EQ(with({{"type", "waypoints"},
                  {"waypoints",
                   {{{"time_s", 0}, {"position_m", {0.4, 0, 0.5}}},
                    {{"time_s", 2}, {"position_m", {0.4, 0, 0.5}}},
                    {{"time_s", 1}, {"position_m", {0.4, 0, 0.5}}}}}}),
            "task.waypoints[2].time_s: must be > the previous waypoint's 2 s (got 1)");
  EXPECT_EQ(with({{"type", "waypoints"}, {"waypoints", nlohmann::json::array()}}),
            "task.waypoints: must be a non-empty array of {time_s, position_m} (got [])");
  EXPECT_EQ(with({{"type", "waypoints"}, {"waypoints", {{{"time_s", 0}}}}}),
            "task.waypoints[0].position_m: required (it has no default)");
  EXPECT_EQ(with({{"type", "trajectory"}}), "task.file: required (it has no default)");
  const std::string missing = kConfigs + "trajectories/no_such.csv";
  EXPECT_EQ(with({{"type", "trajectory"}, {"file", "trajectories/no_such.csv"}}),
            "task.file: " + missing + ": cannot be read");
}

TEST(TaskKeys, TheExampleTrajectoryLoadsWithItsOrientations) {
  nlohmann::json doc = model("panda");
  doc["task"] = {{"type", "trajectory"}, {"file", "trajectories/panda_eight.csv"}};
  const Config c = parseConfig(doc, kConfigs);
  EXPECT_TRUE(c.task.motion->hasOrientation());
  EXPECT_LT((c.task.motion->position(0) - Eigen::Vector3d(0.45, 0, 0.5)).norm(), 1e-12);
  EXPECT_EQ(toJson(c)["task"]["file"], kConfigs + "trajectories/panda_eight.csv");
}

}  // namespace
}  // namespace mpc
