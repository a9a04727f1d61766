// libFuzzer target: a config with --set overrides (mpc::loadConfig); see inputs.h.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tests/fuzz/inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mpc::fuzz::loadConfigBytes(
      std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
