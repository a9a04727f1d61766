#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "harness/app/output.h"
#include "harness_support.h"

namespace mpc {
namespace {

namespace fs = std::filesystem;

class Output : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mpc_output_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string read(const std::string& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

TEST_F(Output, WritesEveryFileWholeAndLeavesNoTemporary) {
  writeFilesAtomically({{path("sub/a.csv"), "a"}, {path("sub/b.json"), "b"}});
  EXPECT_EQ(read(path("sub/a.csv")), "a");
  EXPECT_EQ(read(path("sub/b.json")), "b");
  EXPECT_FALSE(test::holdsATemporary(dir_ / "sub"));
}

TEST_F(Output, AFailedRenameRemovesWhatTheCallWroteAndNothingElse) {
  std::ofstream(path("a.csv")) << "old";
  fs::create_directories(path("b.json/inside"));  // a rename over it fails
  try {
    writeFilesAtomically({{path("a.csv"), "new"}, {path("b.json"), "b"}});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path("b.json") + ": cannot be written: "),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(path("a.csv")));  // renamed into place, then removed
  EXPECT_TRUE(fs::is_directory(path("b.json/inside")));
  EXPECT_FALSE(test::holdsATemporary(dir_));
}

TEST_F(Output, AFailedWriteOfALaterFileLeavesTheEarlierPathsAsTheyWere) {
  std::ofstream(path("a.csv")) << "old";
  std::ofstream(path("taken")) << "a file";  // b.json's directory cannot be made
  EXPECT_THROW(writeFilesAtomically({{path("a.csv"), "new"}, {path("taken/b.json"), "b"}}),
               std::runtime_error);
  EXPECT_EQ(read(path("a.csv")), "old");
  EXPECT_EQ(read(path("taken")), "a file");
  EXPECT_FALSE(test::holdsATemporary(dir_));
}

TEST_F(Output, ALinkAtTheTemporarysNameIsNeverWrittenThrough) {
  std::ofstream(path("victim")) << "untouched";
  const std::string temporary = path("a.json") + ".tmp." + std::to_string(getpid());
  fs::create_symlink(path("victim"), temporary);
  EXPECT_THROW(writeFilesAtomically({{path("a.json"), "new"}}), std::runtime_error);
  EXPECT_EQ(read(path("victim")), "untouched");
  EXPECT_TRUE(fs::is_symlink(temporary));
  EXPECT_FALSE(fs::exists(path("a.json")));
}

TEST_F(Output, OnlyAbsentPathsAndRegularFilesAreOutputPaths) {
  std::ofstream(path("file.json")) << "x";
  fs::create_directories(path("dir.json"));
  fs::create_symlink(path("file.json"), path("link.json"));
  EXPECT_NO_THROW(checkOutputPath(path("absent.json"), "--out"));
  EXPECT_NO_THROW(checkOutputPath(path("file.json"), "--out"));
  for (const char* bad : {"dir.json", "link.json"})
    EXPECT_THROW(checkOutputPath(path(bad), "--out"), InputError) << bad;
  EXPECT_THROW(checkOutputPath("", "--out"), InputError);
  EXPECT_THROW(checkOutputPath(path("trailing/"), "--out"), InputError);
}

TEST(ResultHeader, StampsKindAndSchemaAndRefusesOtherKindsInOneLine) {
  nlohmann::json doc = {{"solver", "agd"}};
  stampResult(doc, "run");
  EXPECT_EQ(doc["kind"], "run");
  EXPECT_EQ(doc["schema"], 1);
  EXPECT_NO_THROW(checkResult(doc, "run", "a.json", "metrics"));
  EXPECT_THROW(stampResult(doc, "metrics"), std::logic_error);
  const auto message = [&](nlohmann::json d, const std::string& kind) {
    try {
      checkResult(d, kind, "a.json", "metrics");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(message(doc, "solve"), "metrics a.json: kind: is \"run\", expected \"solve\"");
  EXPECT_EQ(message({{"solver", "agd"}}, "run"),
            "metrics a.json: kind: missing (not a result file of mpcbench, or an old one)");
  EXPECT_EQ(message({{"kind", "run"}, {"schema", 2}}, "run"),
            "metrics a.json: schema: is 2, this mpcbench reads 1 (rerun the run with this build)");
  EXPECT_EQ(message({{"kind", "run"}}, "run"),
            "metrics a.json: schema: is missing, this mpcbench reads 1 (rerun the run with this "
            "build)");
  EXPECT_EQ(message(nlohmann::json::array(), "run"),
            "metrics a.json: not a result file (not a JSON object)");
}

}  // namespace
}  // namespace mpc
