// configs/README.md's table of solver parameters, generated from the solvers'
// field tables (problems/fields.h): `mpcbench list --params-markdown` prints
// it, and tests/parameter_table_test.cpp fails when the README's differs.
#pragma once

#include <string>

namespace mpc {

// A markdown table, a row per key, for every registered solver in the
// registry's order. A part shown for an earlier solver (ddp-box's ddp keys,
// ddp-al's augmented Lagrangian) is one row naming that solver, followed by
// the rows that differ from it.
std::string solverParameterTable();

}  // namespace mpc
