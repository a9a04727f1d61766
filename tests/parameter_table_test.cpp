#include "solvers/parameter_table.h"

#include <gtest/gtest.h>

#include <set>

#include "solvers/registry.h"
#include "tests/readme_support.h"

namespace mpc {
namespace {

TEST(ParameterTable, ConfigsReadmeIsTheGeneratedTable) {
  const std::string readme = test::betweenMarkers(test::configsReadme(), "solver-params");
  ASSERT_FALSE(readme.empty()) << "configs/README.md lacks its solver-params markers";
  EXPECT_EQ(readme, solverParameterTable())
      << "configs/README.md's solver parameters differ from the solvers' field tables: "
         "run `make readme-tables`";
}

TEST(ParameterTable, MarkersFindTheirTextOnly) {
  const std::string b = test::beginMarker("x"), e = test::endMarker("x");
  EXPECT_EQ(test::betweenMarkers("a\n" + b + "| x |\n" + e + "\nb", "x"), "| x |\n");
  EXPECT_EQ(test::betweenMarkers(e + b, "x"), "");
  EXPECT_EQ(test::betweenMarkers(b + e, "y"), "");
}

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
