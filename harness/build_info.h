// Where a number came from: the commit, compiler and CPU, for every result file.
#pragma once

#include <nlohmann/json.hpp>

namespace mpc {

// {"git_commit", "git_dirty", "compiler", "build_type", "cpu_model", "cores"}
nlohmann::json buildInfo();

}  // namespace mpc
