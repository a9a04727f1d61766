// The cost-term registry: every residual type an ocp.costs entry can name,
// with the factory that reads the entry's own keys. A new term is its
// residual's file pair and one line in terms.cpp's table; the config loader,
// the metrics, the CSV, `mpcbench list` and configs/README.md's table of
// term types (termTypeTable) take it from here.
#pragma once

#include <string>
#include <vector>

#include "problems/costs/cost.h"
#include "problems/params.h"
#include "problems/registry.h"

namespace mpc {

struct TermType {
  const char* name;          // the entry's "type"
  const char* default_name;  // the entry's "name" when it gives none
  const char* residual;      // r, in markdown
  const char* keys;          // the entry's own keys, their defaults and bounds, in markdown
  std::shared_ptr<const Residual> (*make)(Params& keys, const TermContext& context);
};

const Registry<TermType>& termTypes();
// The registry as configs/README.md's markdown table (`mpcbench list --markdown cost-terms`).
std::string termTypeTable();

// One ocp.costs entry: type (required), name (default the type's; the
// metrics' and the CSV's name of the term), weight (running nodes, default 1),
// terminal_weight (default weight; 0 for a term that needs u) and the type's
// own keys. Throws std::invalid_argument naming the key.
Cost parseTerm(Params& entry, const TermContext& context);
// The entry back, every key resolved.
nlohmann::json toJson(const Cost& term);

// Throws std::invalid_argument naming the second term of a name used twice,
// or the list when it has more than kMaxCostTerms terms.
void checkTermList(const std::vector<Cost>& terms);

}  // namespace mpc
