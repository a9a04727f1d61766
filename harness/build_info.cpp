#include "harness/build_info.h"

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

namespace mpc {

namespace {
#ifdef __clang__
const char* const kCompiler = "clang " __clang_version__;
#else
const char* const kCompiler = "gcc " __VERSION__;
#endif

std::string firstLineOf(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return "";
  char buffer[256] = {};
  if (!fgets(buffer, sizeof buffer, pipe.get())) return "";
  std::string line(buffer);
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  return line;
}

std::string cpuModel() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}
}  // namespace

nlohmann::json buildInfo() {
  const std::string git = "git -C " + std::string(MPC_SOURCE_DIR) + " ";
  return {{"git_commit", firstLineOf(git + "rev-parse HEAD 2>/dev/null")},
          {"git_dirty",
           !firstLineOf(git + "status --porcelain --untracked-files=no 2>/dev/null").empty()},
          {"compiler", kCompiler},
          {"build_type", MPC_BUILD_TYPE},
          {"cpu_model", cpuModel()},
          {"cores", std::thread::hardware_concurrency()}};
}

}  // namespace mpc
