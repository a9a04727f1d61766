// What the fuzz targets feed the suite's file loaders. The corpus test
// (tests/fuzz_corpus_test.cpp) replays every committed input through the same
// code, so a crash the fuzzer once found stays fixed in `make test` and
// `make test-asan` without clang.
#pragma once

#include <string_view>

namespace mpc::fuzz {

// A config as `mpcbench run FILE --set ...` loads it: lines starting with
// "--set " are the overrides (in order), the other lines the JSON document,
// written to a file and given to loadConfig. Bad input must come back as an
// InputError naming the file, and a config that loads must parse back from
// its resolved form to itself (config.h); anything else throws
// std::logic_error (or escapes as it is) for the fuzzer to report.
void loadConfigBytes(std::string_view bytes);

// MJCF text written to a file and given to ArmModel::load: a model that does
// not load or is not an arm must come back as a std::runtime_error naming the
// file, never as another exception or an abort.
void loadModelBytes(std::string_view bytes);

// A trajectory CSV (task.type trajectory) written to a file, read and
// interpolated: a bad file must come back as a std::invalid_argument naming
// the file, and a file that reads must give finite targets, unit quaternions,
// at and between its samples; anything else throws std::logic_error.
void loadTrajectoryBytes(std::string_view bytes);

}  // namespace mpc::fuzz
