#include "solvers/parameter_table.h"

#include <gtest/gtest.h>

#include <set>

#include "solvers/registry.h"

namespace mpc {
namespace {

// The documented keys and defaults are what parameters() writes: every key,
// each once, with the value a solver made without parameters has.
TEST(ParameterTable, EverySolversDocsAreItsParameters) {
  for (const std::string& name : solverNames()) {
    const auto solver = makeSolver(name);
    nlohmann::json documented = nlohmann::json::object();
    for (const ParameterPart& part : solver->parameterDocs())
      for (const FieldDoc& f : part.fields) {
        EXPECT_FALSE(documented.contains(f.key)) << name << ": " << f.key << " twice";
        documented[f.key] = f.default_value;
      }
    EXPECT_EQ(documented, solver->parameters()) << name;
  }
}

}  // namespace
}  // namespace mpc
