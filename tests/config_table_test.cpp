// The config's key tables (harness/app/config.cpp): configs/README.md's key
// table is theirs, and every key the echo writes is one of their rows.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "harness/app/config.h"
#include "harness_support.h"

namespace mpc {
namespace {

// Key paths as the docs write them: a list's entries as key[i], and nothing
// below a row whose value the docs leave to another table (the task type's
// terms', the constraint families', the solver's parameters).
void leafPaths(const nlohmann::json& j, const std::string& path, std::set<std::string>& out) {
  static const std::set<std::string> own = {"ocp.costs", "constraints", "solver.params"};
  if (j.is_object() && !own.count(path)) {
    for (const auto& item : j.items())
      leafPaths(item.value(), path.empty() ? item.key() : path + "." + item.key(), out);
  } else if (j.is_array() && !j.empty() && j[0].is_object() && !own.count(path)) {
    for (const auto& entry : j) leafPaths(entry, path + "[i]", out);
  } else {
    out.insert(path);
  }
}

TEST(ConfigTable, EveryKeyTheEchoWritesIsARow) {
  std::set<std::string> documented;
  for (const FieldDoc& f : configKeyDocs()) {
    EXPECT_TRUE(documented.insert(f.key).second) << f.key << " twice";
    EXPECT_FALSE(f.doc.empty()) << f.key;
  }
  // The paper's weights and the list, with the pushes of the disturbance; a
  // task type's own keys are its table's ("Tasks").
  for (const Config& c :
       {loadConfig(test::kDisturbance, {"ocp.ee_orientation_ref=[1,0,0,0]"}),
        loadConfig(test::kCircle, {"ocp.weights={}", "ocp.costs=[{\"type\": \"state_reg\"}]"})}) {
    std::set<std::string> echoed;
    leafPaths(toJson(c), "", echoed);
    const nlohmann::json task_keys = c.task.motion->keys();
    for (const std::string& key : echoed)
      EXPECT_TRUE(documented.count(key) ||
                  (key.rfind("task.", 0) == 0 && task_keys.contains(key.substr(5))))
          << key;
  }
  for (const char* key : {"task.type", "task.start_s", "plant.seed", "solver.budget.mode",
                          "disturbance.pushes[i].force_n", "ocp.weights.state_w"})
    EXPECT_TRUE(documented.count(key)) << key;
}

}  // namespace
}  // namespace mpc
