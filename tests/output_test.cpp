#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "harness/output.h"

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
  EXPECT_FALSE(fs::exists(path("sub/a.csv.tmp")) || fs::exists(path("sub/b.json.tmp")));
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
  EXPECT_FALSE(fs::exists(path("a.csv.tmp")) || fs::exists(path("b.json.tmp")));
}

TEST_F(Output, AFailedWriteLeavesTheOtherPathsAsTheyWere) {
  std::ofstream(path("b.json")) << "old";
  fs::create_directories(path("a.csv.tmp"));  // not ours: it must survive
  EXPECT_THROW(writeFilesAtomically({{path("a.csv"), "a"}, {path("b.json"), "b"}}),
               std::runtime_error);
  EXPECT_TRUE(fs::is_directory(path("a.csv.tmp")));
  EXPECT_EQ(read(path("b.json")), "old");
  EXPECT_FALSE(fs::exists(path("a.csv")) || fs::exists(path("b.json.tmp")));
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

}  // namespace
}  // namespace mpc
