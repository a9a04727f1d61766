// configs/README.md's generated blocks are what mpcbench generates from the
// tables they document (`make readme-tables` writes them).
#include <gtest/gtest.h>

#include "harness/app/commands.h"
#include "harness/loop/settings.h"
#include "tests/readme_support.h"

namespace mpc {
namespace {

TEST(ReadmeTables, ConfigsReadmeHoldsEveryGeneratedTable) {
  const std::string readme = test::configsReadme();
  ASSERT_GE(readmeTableNames().size(), 3u);
  for (const std::string& name : readmeTableNames()) {
    const std::string block = test::betweenMarkers(readme, name);
    ASSERT_FALSE(block.empty()) << "configs/README.md lacks the " << name << " markers";
    EXPECT_EQ(block, readmeTable(name))
        << "configs/README.md's " << name << " block differs from its table: run "
           "`make readme-tables`";
  }
  EXPECT_THROW(readmeTable("cost-term"), InputError);
}

TEST(ReadmeTables, MarkersFindTheirTextOnly) {
  const std::string b = test::beginMarker("x"), e = test::endMarker("x");
  EXPECT_EQ(test::betweenMarkers("a\n" + b + "| x |\n" + e + "\nb", "x"), "| x |\n");
  EXPECT_EQ(test::betweenMarkers(e + b, "x"), "");
  EXPECT_EQ(test::betweenMarkers(b + e, "y"), "");
}

}  // namespace
}  // namespace mpc
