// Where a number came from: the commit, compiler and CPU, for every result file.
// The commit and dirty flag are the sources' when this binary was built
// (cmake/git_state.cmake), whatever the checkout holds when it runs.
#pragma once

#include <nlohmann/json.hpp>

namespace mpc {

// {"git_commit", "git_dirty", "compiler", "build_type", "cpu_model", "cores"}
nlohmann::json buildInfo();

}  // namespace mpc
