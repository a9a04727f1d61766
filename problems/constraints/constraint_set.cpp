#include "problems/constraints/constraint_set.h"

#include <algorithm>
#include <stdexcept>

#include "problems/constraints/ee_half_spaces.h"
#include "problems/constraints/state_bounds.h"

namespace mpc {

const Registry<ConstraintType>& constraintTypes() {
  static const Registry<ConstraintType> registry(
      "constraint family",
      {{"joint_position",
        "the joint position bounds lower + margin <= q_k <= upper - margin on nodes 1..N "
        "(g = (q - upper, lower - q) <= 0, rad).",
        {{"lower_rad`, `upper_rad", "the model's joint ranges", "rad",
          "per-joint ranges (nv numbers each); a joint without a range in the model needs them."},
         {"margin_rad", "`0`", "rad",
          "shrinks every range at both ends, in [0, 10]; no range may become empty."}},
        parseJointPosition, nullptr},
       {"joint_velocity",
        "the joint velocity bounds |v_i| <= limit_i on nodes 1..N (g = (v - limit, -limit - v), "
        "rad/s).",
        {{"limit_rad_s",
          "KUKA's LBR iiwa 14 R820 limits, 85, 85, 100, 75, 130, 135, 135 deg/s (iiwa14 models "
          "only)",
          "rad/s", "per-joint limits (nv numbers, each > 0); required for any other model."}},
        parseJointVelocity, nullptr},
       {"ee_half_spaces",
        "end-effector half-spaces n . p_ee <= c on nodes 1..N (a wall, a table, a ceiling). "
        "g = n . p_ee - c is the signed distance in metres.",
        {{"planes", "required", "", "a non-empty list, each `{normal, offset_m, site}`."},
         {"planes[j].normal", "required", "",
          "n, world frame, pointing out of the allowed side: a unit vector to 1e-6 (then "
          "normalised exactly; a vector of another length is an error, not rescaled)."},
         {"planes[j].offset_m", "required", "m", "c, in [-100, 100]."},
         {"planes[j].site", "`ee_site`", "",
          "the site whose position p_ee is for this plane, by name, as the `ee_position` term's "
          "`site` (planes may keep different sites on their sides); `plant.model` must have a "
          "site of that name too."}},
        parseHalfSpaces, parseHalfSpaces}});
  return registry;
}

std::string constraintTypeTable() {
  std::string table = "| key | default | unit | meaning |\n|---|---|---|---|\n";
  for (const ConstraintType& t : constraintTypes().entries()) {
    const std::string name = "`" + std::string(t.name) + "`";
    table += markdownRow({name + " entry", "", "", t.doc});
    for (const KeyDoc& k : t.keys)
      table += markdownRow({name + ": `" + k.key + "`", k.default_text, k.unit, k.meaning});
  }
  return table;
}

std::shared_ptr<const Residual> parseFamilyKey(const ConstraintType& type, Params& constraints,
                                               const ArmModel& arm) {
  if (type.parse_items) {
    const std::string key = constraints.keyPath(type.name);
    const nlohmann::json& items = constraints.raw(type.name);
    if (items.is_null() || (items.is_array() && items.empty())) return nullptr;
    return type.parse_items(items, key, arm);
  }
  Params entry = constraints.object(type.name);
  const bool enabled = entry.boolean("enabled", false);
  return type.parse(entry, arm, enabled);
}

void sortFamilies(std::vector<ConstraintFamily>& families) {
  const std::vector<ConstraintType>& types = constraintTypes().entries();
  const auto rank = [&](const ConstraintFamily& f) {
    return &constraintTypes().at(f.name) - types.data();
  };
  std::stable_sort(families.begin(), families.end(),
                   [&](const ConstraintFamily& a, const ConstraintFamily& b) {
                     return rank(a) < rank(b);
                   });
}

nlohmann::json toJson(const std::vector<ConstraintFamily>& families) {
  nlohmann::json j = nlohmann::json::object();
  for (const ConstraintType& type : constraintTypes().entries())
    j[type.name] = type.parse_items ? nlohmann::json::array() : nlohmann::json{{"enabled", false}};
  for (const ConstraintFamily& f : families) {
    const nlohmann::json keys = f.residual->keys();
    if (constraintTypes().at(f.name).parse_items) {
      j[f.name] = keys.begin().value();  // the bare items: the family's one key
    } else {
      j[f.name] = keys;
      j[f.name]["enabled"] = true;
    }
  }
  return j;
}

ConstraintSet::ConstraintSet(const std::vector<ConstraintFamily>& families, int nv) : nv_(nv) {
  size_t next_type = 0;
  const auto& types = constraintTypes().entries();
  for (const ConstraintFamily& f : families) {
    const std::string key = "constraints." + f.name;
    while (next_type < types.size() && types[next_type].name != f.name) ++next_type;
    if (next_type == types.size())
      throw std::invalid_argument(key + ": not a family, or out of the registry's order");
    ++next_type;
    if (const auto* bounds = dynamic_cast<const StateBounds*>(f.residual.get()))
      if (bounds->nv() != nv)
        throw std::invalid_argument(key + ": needs nv = " + std::to_string(nv) + " bounds");
    families_.push_back({f.name, f.residual, dim_});
    dim_ += f.residual->size();
  }
}

std::vector<std::vector<int>> ConstraintSet::addFrames(DynamicsData& d) const {
  std::vector<std::vector<int>> frames;
  for (const Family& f : families_) frames.push_back(f.residual->addFrames(d));
  return frames;
}

std::unique_ptr<ConstraintSet::Data> ConstraintSet::createData(
    const std::vector<std::vector<int>>& frames) const {
  auto data = std::make_unique<Data>(2 * nv_, nv_);
  for (size_t i = 0; i < families_.size(); ++i) {
    const Residual& r = *families_[i].residual;
    data->families.push_back(r.createData());
    data->families.back()->frames = frames[i];
    data->rx.push_back(Mat::Zero(r.size(), 2 * nv_));
    data->ru.push_back(Mat::Zero(r.size(), nv_));
  }
  return data;
}

// The families need no u (dg/du = 0): an empty one, as at the terminal node.
void ConstraintSet::calc(Data& data, const DynamicsData& d, const VecRef& x, VecOut g) const {
  const VecRef u = x.head(0);
  for (size_t i = 0; i < families_.size(); ++i) {
    const Family& f = families_[i];
    ResidualData& r = *data.families[i];
    f.residual->calc(r, {x, u, d});
    g.segment(f.row, f.residual->size()) = r.r;
  }
}

void ConstraintSet::addJacobianTransposeTimes(Data& data, const DynamicsData& d, const VecRef& x,
                                              const VecRef& w, VecOut lx) const {
  const VecRef u = x.head(0);
  for (size_t i = 0; i < families_.size(); ++i) {
    const Family& f = families_[i];
    data.products.lx.setZero();
    f.residual->addVjp(*data.families[i], {x, u, d}, 1.0, w.segment(f.row, f.residual->size()),
                       data.products);
    lx += data.products.lx;
  }
}

void ConstraintSet::jacobian(Data& data, const DynamicsData& d, const VecRef& x,
                             MatOut gx) const {
  const VecRef u = x.head(0);
  for (size_t i = 0; i < families_.size(); ++i) {
    const Family& f = families_[i];
    f.residual->jacobians(*data.families[i], {x, u, d}, data.rx[i], data.ru[i]);
    gx.middleRows(f.row, f.residual->size()) = data.rx[i];
  }
}

double violation(const VecRef& g, int row, int n) {
  return n == 0 ? 0.0 : std::max(0.0, g.segment(row, n).maxCoeff());
}

}  // namespace mpc
