#include "harness/loop/build_info.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>

namespace mpc {
namespace {

namespace fs = std::filesystem;

// The command's standard output without its trailing newlines.
std::string outputOf(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return "";
  std::string out;
  char buffer[256];
  while (fgets(buffer, sizeof buffer, pipe.get())) out += buffer;
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

bool isCommitOrUnknown(const std::string& s) {
  return s == "unknown" || std::regex_match(s, std::regex("[0-9a-f]{40}"));
}

TEST(BuildInfo, RecordsTheCommitTheBinaryWasBuiltFrom) {
  const std::string commit = buildInfo()["git_commit"];
  EXPECT_TRUE(isCommitOrUnknown(commit)) << commit;
  // The tests run right after their build (make test), so HEAD now is the
  // commit that was built.
  const std::string head = outputOf("git -C '" MPC_SOURCE_DIR "' rev-parse HEAD 2>/dev/null");
  EXPECT_EQ(commit, head.empty() ? "unknown" : head)
      << "the test binary is older than HEAD: rebuild it";
}

// Sets an environment variable for the scope, then restores it.
class ScopedEnvironment {
 public:
  ScopedEnvironment(const char* name, const char* value) : name_(name) {
    const char* old = std::getenv(name);
    had_value_ = old != nullptr;
    if (had_value_) old_ = old;
    setenv(name, value, 1);
  }
  ~ScopedEnvironment() {
    if (had_value_) setenv(name_, old_.c_str(), 1);
    else unsetenv(name_);
  }
  ScopedEnvironment(const ScopedEnvironment&) = delete;
  ScopedEnvironment& operator=(const ScopedEnvironment&) = delete;

 private:
  const char* name_;
  bool had_value_;
  std::string old_;
};

// A binary reports the sources it was built from, not whatever the checkout
// holds when it runs: with no git to be found, the answer does not change.
// (Asking git at run time, this reads an empty commit here.)
TEST(BuildInfo, DoesNotAskGitWhenTheProgramRuns) {
  const nlohmann::json built = buildInfo();
  ScopedEnvironment no_programs("PATH", "");
  const nlohmann::json now = buildInfo();
  EXPECT_EQ(now["git_commit"], built["git_commit"]);
  EXPECT_EQ(now["git_dirty"], built["git_dirty"]);
}

// What the build's script (cmake/git_state.cmake) records for a directory.
struct GitState {
  std::string commit, dirty;
};

const std::string kScript = MPC_SOURCE_DIR "/cmake/git_state.cmake";

GitState gitStateOf(const fs::path& dir, const fs::path& header) {
  const std::string command = std::string("'") + MPC_CMAKE_COMMAND + "' -DMPC_SOURCE_DIR='" +
                              dir.string() + "' -DMPC_OUTPUT='" + header.string() + "' -P '" +
                              kScript + "'";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(header);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  std::smatch commit, dirty;
  EXPECT_TRUE(std::regex_search(s, commit, std::regex("MPC_GIT_COMMIT \"([^\"]*)\""))) << s;
  EXPECT_TRUE(std::regex_search(s, dirty, std::regex("MPC_GIT_DIRTY (\\w+)"))) << s;
  return {commit.size() > 1 ? commit[1].str() : "", dirty.size() > 1 ? dirty[1].str() : ""};
}

TEST(BuildInfo, ScriptRecordsTheCommitAndTrackedChangesButNotUntrackedFiles) {
  ASSERT_TRUE(fs::exists(kScript)) << kScript;
  const fs::path dir =
      fs::temp_directory_path() / ("mpcbench-git-state-" + std::to_string(getpid()));
  const fs::path repo = dir / "repo", header = dir / "git_state.h";
  fs::remove_all(dir);
  fs::create_directories(repo);
  const std::string git = "git -C '" + repo.string() + "' ";

  const GitState outside = gitStateOf(repo, header);
  EXPECT_EQ(outside.commit, "unknown");
  EXPECT_EQ(outside.dirty, "false");

  ASSERT_EQ(std::system((git + "init -q && echo a > '" + (repo / "tracked").string() + "' && " +
                         git + "add tracked && " + git +
                         "-c user.name=t -c user.email=t@t -c commit.gpgsign=false "
                         "commit -q -m first")
                            .c_str()),
            0);
  const std::string head = outputOf(git + "rev-parse HEAD");
  const GitState clean = gitStateOf(repo, header);
  EXPECT_EQ(clean.commit, head);
  EXPECT_TRUE(isCommitOrUnknown(clean.commit)) << clean.commit;
  EXPECT_EQ(clean.dirty, "false");

  // An unchanged state leaves the header alone, so nothing rebuilds.
  const auto long_ago = fs::last_write_time(header) - std::chrono::hours(1);
  fs::last_write_time(header, long_ago);
  gitStateOf(repo, header);
  EXPECT_EQ(fs::last_write_time(header), long_ago);

  std::ofstream(repo / "untracked") << "b\n";
  EXPECT_EQ(gitStateOf(repo, header).dirty, "false") << "an untracked file is not a change";
  std::ofstream(repo / "tracked") << "changed\n";
  const GitState dirty = gitStateOf(repo, header);
  EXPECT_EQ(dirty.commit, head);
  EXPECT_EQ(dirty.dirty, "true");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mpc
