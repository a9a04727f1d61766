#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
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

TEST(FuzzCorpus, EveryConfigInputLoadsOrIsBadInputNamingTheFile) {
  const auto files = corpus("config");
  ASSERT_FALSE(files.empty());
  for (const fs::path& file : files)
    EXPECT_NO_THROW(fuzz::loadConfigBytes(contents(file))) << file;
}

TEST(FuzzCorpus, EveryModelInputLoadsOrIsAnErrorNamingTheFile) {
  const auto files = corpus("model");
  ASSERT_FALSE(files.empty());
  for (const fs::path& file : files)
    EXPECT_NO_THROW(fuzz::loadModelBytes(contents(file))) << file;
}

}  // namespace
}  // namespace mpc
