#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "solvers/registry.h"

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
