#include "problems/costs/terms.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "problems/costs/cost_sum.h"
#include "problems/costs/ee_orientation.h"
#include "problems/costs/ee_position.h"
#include "problems/costs/joint_velocity.h"
#include "problems/costs/state_regularisation.h"
#include "problems/costs/torque_regularisation.h"
#include "problems/keys.h"

namespace mpc {

const Registry<TermType>& termTypes() {
  static const Registry<TermType> registry(
      "cost term type",
      {{"state_reg", "state_reg", "r = s .* (x - x_ref); state_w: s (nx)", makeStateRegularisation},
       {"ee_position", "ee_tracking",
        "r = p_s(q) - p_k, p_k the task's target; site: s (default ee_site); reaching_weight, "
        "reaching_terminal_weight: the weights before the task's start",
        makeEePosition},
       {"torque_reg", "torque_reg", "r = t .* (u - g(q)), running nodes only; torque_w: t (nu)",
        makeTorqueRegularisation},
       {"ee_orientation", "ee_orientation",
        "r = log(R_k^T R_s(q)) in so(3); site: s (default ee_site); reference: R_k, "
        "[w, x, y, z] (default: at x_ref)",
        makeEeOrientation},
       {"joint_velocity", "joint_velocity", "r = s .* v; velocity_w: s (nv)", makeJointVelocity}});
  return registry;
}

Cost parseTerm(Params& entry, const TermContext& context) {
  if (!entry.has("type"))
    throw std::invalid_argument(entry.keyPath("type") + ": missing (one of " +
                                termTypes().joinedNames() + ")");
  const TermType& t = keys::oneOf(entry, "type", "", termTypes());
  const double inf = std::numeric_limits<double>::infinity();
  const std::string name = entry.string("name", t.default_name);
  const double weight = entry.number("weight", 1.0, 0, inf);
  std::shared_ptr<const Residual> residual = t.make(entry, context);
  const bool running_only = residual->needs() & kNeedsControl;
  const double terminal = entry.number("terminal_weight", running_only ? 0 : weight, 0, inf);
  if (running_only && terminal != 0)
    throw std::invalid_argument(entry.keyPath("terminal_weight") +
                                ": must be 0 (the term needs u: it has no terminal part)");
  entry.finish();
  return Cost(t.name, name, std::move(residual), weight, terminal);
}

nlohmann::json toJson(const Cost& term) {
  nlohmann::json j = term.residual().keys();
  j["type"] = term.type();
  j["name"] = term.name();
  j["weight"] = term.weight(false);
  j["terminal_weight"] = term.weight(true);
  return j;
}

void checkTermList(const std::vector<Cost>& terms) {
  if (static_cast<int>(terms.size()) > kMaxCostTerms)
    throw std::invalid_argument("ocp.costs: at most " + std::to_string(kMaxCostTerms) +
                                " terms (got " + std::to_string(terms.size()) + ")");
  for (size_t i = 0; i < terms.size(); ++i) {
    const std::string& name = terms[i].name();
    // The metrics' running_cost.<name> beside its mean and the CSV's
    // <name>_cost beside running_cost.
    const bool word = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
    if (!word || name == "mean" || name == "running")
      throw std::invalid_argument("ocp.costs[" + std::to_string(i) + "].name: '" + name +
                                  "' must be lower-case letters, digits and _, and not "
                                  "'mean' or 'running'");
    for (size_t j = 0; j < i; ++j)
      if (terms[i].name() == terms[j].name())
        throw std::invalid_argument("ocp.costs[" + std::to_string(i) + "].name: '" +
                                    terms[i].name() + "' is the name of ocp.costs[" +
                                    std::to_string(j) + "] too (names must be unique)");
  }
}

}  // namespace mpc
