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
#include "problems/fields.h"
#include "problems/keys.h"

namespace mpc {

const Registry<TermType>& termTypes() {
  static const Registry<TermType> registry(
      "cost term type",
      {{"state_reg", "state_reg", "s .* (x - x_ref)",
        "`state_w`: s, nx entries >= 0 (default: the model's `ocp.weights.state_w`).",
        makeStateRegularisation},
       {"ee_position", "ee_tracking",
        "p_s(q) - p_k, p_s the position of site s, p_k the task's target at node k",
        "`site`: s, a site of `model` by name (default `ee_site`; `iiwa14.xml` also has "
        "`\"elbow\"`, on joint 4's axis; an unknown name is an error listing the model's sites; "
        "the metrics echo it only when given); `reaching_weight` (default `1`), "
        "`reaching_terminal_weight` (default `10 ocp.dt_s`): the running and terminal weights "
        "before the task's start (`task.schedule`); the entry's `weight` and `terminal_weight` "
        "hold from the start. The task drives the list's first term of this type.",
        makeEePosition},
       {"torque_reg", "torque_reg", "t .* (u - g(q)), running nodes only",
        "`torque_w`: t, nv entries >= 0 (default: the model's `ocp.weights.torque_w`, else "
        "ones).",
        makeTorqueRegularisation},
       {"ee_orientation", "ee_orientation",
        "log(R_k^T R_s(q)) in so(3), R_s the rotation of site s",
        "`site`: s, as `ee_position`'s; `reference`: R_k of every node, `[w, x, y, z]` of norm 1 "
        "within 1e-6 (default: the site's orientation at x_ref; a trajectory task with "
        "orientations sets each node's).",
        makeEeOrientation},
       {"joint_velocity", "joint_velocity", "s .* v",
        "`velocity_w`: s, nv entries >= 0 (default ones).", makeJointVelocity}});
  return registry;
}

std::string termTypeTable() {
  std::string table = "| type | default name | residual r | its own keys |\n|---|---|---|---|\n";
  for (const TermType& t : termTypes().entries())
    table += markdownRow({"`" + std::string(t.name) + "`", "`" + std::string(t.default_name) + "`",
                          t.residual, t.keys});
  return table;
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
