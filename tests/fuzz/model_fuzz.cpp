// libFuzzer target: MJCF text (mpc::ArmModel::load); see inputs.h.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tests/fuzz/inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mpc::fuzz::loadModelBytes(
      std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
