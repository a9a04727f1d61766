#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tests/fuzz/inputs.h"

namespace mpc {
namespace {

namespace fs = std::filesystem;

// tests/fuzz/corpus/<target>: the fuzzer's seeds and every input that once
// failed it (named after the bug), in a fixed order.
std::vector<fs::path> corpus(const std::string& target) {
  std::vector<fs::path> files;
  for (const auto& entry :
       fs::directory_iterator(fs::path(MPC_SOURCE_DIR) / "tests/fuzz/corpus" / target))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string contents(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Each libFuzzer target's corpus through its loader (tests/fuzz/inputs.h): a
// new target is its NAME_fuzz.cpp and a line here.
const std::pair<const char*, void (*)(std::string_view)> kTargets[] = {
    {"config", fuzz::loadConfigBytes},
    {"model", fuzz::loadModelBytes},
    {"trajectory", fuzz::loadTrajectoryBytes},
};

TEST(FuzzCorpus, EveryLibFuzzerInputLoadsOrIsAnErrorNamingTheFile) {
  for (const auto& [target, load] : kTargets) {
    const auto files = corpus(target);
    EXPECT_FALSE(files.empty()) << target;
    for (const fs::path& file : files) EXPECT_NO_THROW(load(contents(file))) << file;
  }
}

TEST(FuzzCorpus, EveryLibFuzzerTargetHasItsCorpusReplayed) {
  const std::string suffix = "_fuzz";  // NAME_fuzz.cpp, as CMakeLists.txt builds them
  for (const auto& entry : fs::directory_iterator(fs::path(MPC_SOURCE_DIR) / "tests/fuzz")) {
    const std::string stem = entry.path().stem().string();
    if (entry.path().extension() != ".cpp" || stem.size() <= suffix.size() ||
        stem.substr(stem.size() - suffix.size()) != suffix)
      continue;
    const std::string target = stem.substr(0, stem.size() - suffix.size());
    EXPECT_TRUE(std::any_of(std::begin(kTargets), std::end(kTargets),
                            [&](const auto& t) { return target == t.first; }))
        << entry.path() << " has no line in kTargets";
  }
}

}  // namespace
}  // namespace mpc
