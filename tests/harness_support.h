// The harness's configs as its tests use them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "harness/app/config.h"
#include "harness/loop/assembly.h"
#include "harness/loop/closed_loop.h"
#include "harness/loop/open_loop.h"

namespace mpc::test {

inline const std::string kCircle = std::string(MPC_SOURCE_DIR) + "/configs/circle.json";
inline const std::string kDisturbance = std::string(MPC_SOURCE_DIR) + "/configs/disturbance.json";

// The circle config cut to a short run that still covers the circle's start
// at 2 s (AGD takes ~0.1 ms per cycle; a test file stays within seconds).
inline Config shortCircle(double duration_s, std::vector<std::string> overrides = {}) {
  overrides.insert(overrides.begin(), "duration_s=" + std::to_string(duration_s));
  return loadConfig(kCircle, overrides);
}

// config's closed loop on what assemble(config) builds, as `mpcbench run` runs it.
inline RunResult runAssembled(const Config& config, const RunOptions& options = {}) {
  return runClosedLoop(config, assemble(config), options);
}

// config's open-loop problem on what assemble(config) builds.
inline OpenLoopProblem openLoopAssembled(const Config& config) {
  return openLoopProblem(config, assemble(config));
}

// Whether dir holds a result file's temporary (see writeFilesAtomically).
inline bool holdsATemporary(const std::filesystem::path& dir) {
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().filename().string().find(".tmp.") != std::string::npos) return true;
  return false;
}

}  // namespace mpc::test
