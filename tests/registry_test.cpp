#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "harness/app/config.h"
#include "harness/loop/tasks/registry.h"
#include "problems/dynamics.h"
#include "problems/keys.h"
#include "solvers/registry.h"
#include "support.h"

namespace mpc {
namespace {

TEST(Registry, UnknownSolverListsTheValidOnes) {
  try {
    makeSolver("sqp");
    FAIL();
  } catch (const std::invalid_argument& e) {
    for (const std::string& name : solverNames())
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

// Every list reads through Registry<Entry>: the names in table order, one error.
TEST(Registry, EveryListNamesItsEntriesAndRejectsOthersTheSameWay) {
  EXPECT_TRUE(test::holdsInOrder(solverNames(), {"agd", "agd-al", "ddp", "ddp-al", "ddp-box", "gd",
                                                 "ipopt", "nesterov"}));
  EXPECT_EQ(dynamicsProviders().names(), std::vector<std::string>({"analytic", "mujoco-fd"}));
  EXPECT_TRUE(test::holdsInOrder(taskTypes().names(),
                                 {"circle", "figure_eight", "waypoints", "trajectory"}));
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string solvers = solverTypes().joinedNames();
  EXPECT_EQ(message([] { makeSolver("sqp"); }), "unknown solver 'sqp' (valid: " + solvers + ")");
  EXPECT_EQ(message([] { makeDynamicsProvider("rk4", nullptr); }),
            "unknown dynamics provider 'rk4' (valid: analytic, mujoco-fd)");
  EXPECT_EQ(message([] { solverRoles("sqp"); }).rfind("unknown solver 'sqp'", 0), 0u);
  EXPECT_EQ(message([] { scenarios().at("square"); }),
            "unknown scenario 'square' (valid: circle, disturbance, circle-wall, "
            "circle-joint-limit)");
  // Read from a config key, the error names the key path.
  const nlohmann::json doc = {{"solver", {{"name", "sqp"}}}};
  EXPECT_EQ(message([&] {
              Params p(doc, "");
              Params s = p.object("solver");
              keys::oneOf(s, "name", "agd", solverTypes());
            }),
            "solver.name: unknown solver 'sqp' (valid: " + solvers + ")");
  Params absent(nlohmann::json::object(), "");
  EXPECT_STREQ(keys::oneOf(absent, "provider", "mujoco-fd", dynamicsProviders()).name, "mujoco-fd");
}

// One rule for both keys that take a quaternion (ocp.ee_orientation_ref and
// an ee_orientation term's reference): unit within 1e-6, not normalised.
TEST(Registry, AUnitQuaternionKeyIsCheckedInOnePlace) {
  const nlohmann::json doc = {{"near", {1 + 5e-7, 0, 0, 0}}, {"far", {1, 0.01, 0, 0}}};
  Params p(doc, "ocp");
  EXPECT_FALSE(keys::unitQuaternion(p, "absent"));
  const auto near = keys::unitQuaternion(p, "near");
  ASSERT_TRUE(near);
  EXPECT_EQ(near->w(), 1 + 5e-7);
  try {
    keys::unitQuaternion(p, "far");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("ocp.far: must be a unit quaternion [w, x, y, z] "
                                          "(norm within 1e-6 of 1, got 1.00005)",
                                          0),
              0u)
        << e.what();
  }
}

TEST(Registry, EverySolversResolvedParametersAreAValidConfiguration) {
  for (const std::string& name : solverNames()) {
    const nlohmann::json p = makeSolver(name)->parameters();
    EXPECT_EQ(makeSolver(name, p)->parameters(), p) << name;
  }
}

// Every default changed to another valid value: halved numbers (integers at
// least 1), flipped flags.
nlohmann::json changed(const nlohmann::json& params) {
  nlohmann::json out = params;
  for (auto& [key, value] : out.items()) {
    if (value.is_boolean()) value = !value.get<bool>();
    else if (value.is_number_integer()) value = std::max(value.get<int>() / 2, 1);
    else if (value.is_number()) value = 0.5 * value.get<double>();
  }
  return out;
}

TEST(Registry, ARejectedSettingLeavesEverySolverAsItWas) {
  for (const std::string& name : solverNames()) {
    auto solver = makeSolver(name);
    const nlohmann::json before = solver->parameters();
    nlohmann::json valid = changed(before);
    ASSERT_NE(makeSolver(name, valid)->parameters(), before) << name << ": nothing to change";
    nlohmann::json invalid = valid;
    invalid["not_a_key"] = 1;  // rejected only after every known key was read
    EXPECT_THROW(solver->setParameters(invalid), std::invalid_argument) << name;
    EXPECT_EQ(solver->parameters(), before) << name;
  }
}

}  // namespace
}  // namespace mpc
