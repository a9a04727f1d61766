#include "solvers/parameter_table.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "solvers/registry.h"

namespace mpc {
namespace {

const char kBegin[] = "<!-- solver-params:begin -->\n";
const char kEnd[] = "<!-- solver-params:end -->";

// The text between the markers; "" when they are missing.
std::string betweenMarkers(const std::string& text) {
  const size_t begin = text.find(kBegin), end = text.find(kEnd);
  if (begin == std::string::npos || end == std::string::npos || end < begin) return "";
  return text.substr(begin + sizeof kBegin - 1, end - begin - (sizeof kBegin - 1));
}

TEST(ParameterTable, ConfigsReadmeIsTheGeneratedTable) {
  std::ifstream in(std::string(MPC_SOURCE_DIR) + "/configs/README.md");
  ASSERT_TRUE(in) << "configs/README.md";
  std::stringstream text;
  text << in.rdbuf();
  const std::string readme = betweenMarkers(text.str());
  ASSERT_FALSE(readme.empty()) << "configs/README.md lacks " << kBegin << " ... " << kEnd;
  EXPECT_EQ(readme, solverParameterTable())
      << "configs/README.md's solver parameters differ from the solvers' field tables: "
         "paste `mpcbench list --params-markdown` between the markers";
}

TEST(ParameterTable, MarkersFindTheirTextOnly) {
  EXPECT_EQ(betweenMarkers(std::string("a\n") + kBegin + "| x |\n" + kEnd + "\nb"), "| x |\n");
  EXPECT_EQ(betweenMarkers(std::string(kEnd) + kBegin), "");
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
