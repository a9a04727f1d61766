// libFuzzer target: a trajectory CSV (mpc::readTrajectoryFile and the task's
// interpolation); see inputs.h.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tests/fuzz/inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mpc::fuzz::loadTrajectoryBytes(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
