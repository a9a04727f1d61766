#include "harness/app/config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "harness/app/model_defaults.h"
#include "harness/loop/assembly.h"
#include "problems/costs/terms.h"
#include "problems/fields.h"
#include "problems/keys.h"
#include "problems/params.h"
#include "solvers/registry.h"

namespace mpc {

namespace {

const double kInf = std::numeric_limits<double>::infinity();
const char* const kDefaultModel = MPC_SOURCE_DIR "/problems/models/iiwa14_authors.xml";

// Four 1 s pushes of 30 to 40 N in different directions, each 2 s after the
// previous one has ended so that every recovery is measured on its own.
std::vector<Push> defaultPushes() {
  return {{4.0, 1.0, {0, 30, 0}},
          {7.0, 1.0, {0, 0, -40}},
          {10.0, 1.0, {-30, 0, 0}},
          {13.0, 1.0, {20, -20, 20}}};
}

using keys::fail;
using keys::show;

using keys::positive;
using keys::vector;

using keys::resolvePath;

// A per-dof value: one number for every dof or an array of nv, each >= 0.
Vec perDof(Params& p, const std::string& key, int nv) {
  const nlohmann::json& j = p.raw(key);
  if (!j.is_null() && !j.is_number() && !j.is_array())
    fail(p.keyPath(key), "must be a number or an array of " + std::to_string(nv) +
                             " numbers (got " + j.dump() + ")");
  Vec v = Vec::Zero(nv);
  if (j.is_number())
    v.setConstant(j.get<double>());
  else
    v = vector(p, key, v, nv);
  for (int i = 0; i < nv; ++i)
    if (!(v[i] >= 0))
      fail(p.keyPath(key) + (j.is_number() ? "" : "[" + std::to_string(i) + "]"),
           "must be >= 0 (got " + show(v[i]) + ")");
  return v;
}

// A key a model must give a value for, from its defaults file or the config.
std::string noModelDefault(const Config& c) {
  return "required: no default for the model " + c.model + " (its defaults file " +
         modelDefaultsPath(c.model) + " has none, configs/README.md \"Model defaults\")";
}

nlohmann::json toJson(const Eigen::Ref<const Eigen::VectorXd>& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// A row's doc with a default no single value states.
FieldDoc described(const std::string& key, const std::string& default_text,
                   const std::string& range, const std::string& unit, const std::string& doc) {
  return {key, nullptr, range, unit, doc, default_text};
}

// The plant's model, after the OCP's model is loaded (the plant defaults to it).
void readPlantModel(Params& o, const std::string& base_dir, Config& c, Assembly& models) {
  PlantConfig& plant = c.plant;
  const std::string model_key = o.keyPath("model");
  plant.model = o.has("model") ? resolvePath(o.string("model", ""), base_dir) : c.model;
  models.plant_arm = models.arm;
  if (plant.model == c.model) return;
  try {
    models.plant_arm = ArmModel::load(plant.model, c.ee_site);
  } catch (const std::exception& e) {
    fail(model_key, e.what());
  }
  const mjModel *ocp = models.arm->mj(), *own = models.plant_arm->mj();
  if (own->nv != ocp->nv)
    fail(model_key, plant.model + " has " + std::to_string(own->nv) + " dofs, model " + c.model +
                        " " + std::to_string(ocp->nv));
  // One control cycle is one plant step and one step of the OCP's model's clock.
  if (own->opt.timestep != ocp->opt.timestep)
    fail(model_key, plant.model + " has timestep " + show(own->opt.timestep) + " s, model " +
                        c.model + " " + show(ocp->opt.timestep) + " s");
}

// A per-dof row of the plant: one number for every dof or an array of nv.
void perDofRow(FieldTable<Config>& t, const Assembly& models, const std::string& key,
               Vec PlantConfig::*member, const std::string& unit, const std::string& doc) {
  t.custom({key, 0, ">= 0, per dof", unit, doc, ""},
           [=, &models](Params& p, Config& c) {
             c.plant.*member = perDof(p, key, models.arm->nv());
           },
           [=](const Config& c, nlohmann::json& j) { j[key] = toJson(c.plant.*member); });
}

FieldTable<Config> plantTable(const std::string& base_dir, Assembly& models) {
  FieldTable<Config> t;
  t.custom({"model", nullptr, "", "path",
            "the plant's own MuJoCo model (relative paths as `model`): same number of dofs and "
            "timestep as `model`, with the site `ee_site` and the body `disturbance.body`; the "
            "OCP keeps `model`. E.g. `../problems/models/iiwa14.xml` (Menagerie's inertials) "
            "under the authors' `iiwa14_authors.xml`: two published parameter sets of one arm",
            "`model`"},
           [=, &models](Params& p, Config& c) { readPlantModel(p, base_dir, c, models); },
           [](const Config& c, nlohmann::json& j) { j["model"] = c.plant.model; });
  // One control cycle is one plant step and one step of the OCP's model's
  // clock, so a new timestep retimes both models; the OCP's dt_s and horizon
  // stay. The lower bound keeps a run's cycle records in memory.
  t.number("timestep_s", MPC_FIELD(plant.timestep_s),
           {"the model's `opt.timestep` (1 ms)",
            [&models](const Config&) { return models.arm->mj()->opt.timestep; }},
           in(1e-5, 0.1), "s",
           "the control cycle: the plant's integration step and the step of the OCP's model's "
           "clock, both set to it (0.1 ms is 10 kHz). The OCP's `ocp.dt_s` and `ocp.horizon` "
           "stay; times in seconds (`task.*`, pushes, `duration_s`) stay, so a run has "
           "`duration_s / timestep_s` cycles; in `iterations` mode the deadline "
           "`deadline_misses` counts against is this cycle, in the timed modes it stays "
           "`solver.budget.wall_us` (set it to the cycle to ask whether the solver keeps up)");
  t.number("payload_kg", MPC_FIELD(plant.payload_kg), 0, in(0, 1000), "kg",
           "a point mass added to the plant's body that carries `ee_site` (`link7`) only: the "
           "body's mass, centre of mass and inertia (parallel axes) change as the compiler would "
           "make them; the OCP does not know it");
  t.custom({"payload_offset_m", nlohmann::json::array({0, 0, 0}), "each in [-10, 10]", "m",
            "where the point mass sits, in that body's frame (`ee` is at (0, 0, 0.04))", ""},
           [](Params& p, Config& c) {
             Eigen::Vector3d& at = c.plant.payload_offset_m;
             at = vector(p, "payload_offset_m", at, 3);
             for (int i = 0; i < 3; ++i)
               if (!(std::abs(at[i]) <= 10))
                 fail(p.keyPath("payload_offset_m") + "[" + std::to_string(i) + "]",
                      "must be in [-10, 10] (got " + show(at[i]) + ")");
           },
           [](const Config& c, nlohmann::json& j) {
             j["payload_offset_m"] = toJson(c.plant.payload_offset_m);
           });
  perDofRow(t, models, "frictionloss", &PlantConfig::frictionloss, "N m",
            "dry joint friction (MuJoCo's `frictionloss`), added to the plant model's own: one "
            "number for every dof or an array of nv");
  perDofRow(t, models, "damping", &PlantConfig::damping, "N m s/rad",
            "viscous joint damping, added to the plant model's own, per dof as `frictionloss`");
  perDofRow(t, models, "armature", &PlantConfig::armature, "kg m^2",
            "rotor inertia, added to the plant model's own, per dof as `frictionloss`");
  t.number("ocp_mass_scale", MPC_FIELD(plant.ocp_mass_scale), 1, positiveUpTo(100), "",
           "the OCP's link masses and inertias times this (the centres of mass stay); the plant "
           "keeps the true ones");
  t.integer("measurement_delay_cycles", MPC_FIELD(plant.measurement_delay_cycles), 0, 0, 10000,
            "cycles",
            "d: the solver of cycle i sees the plant's state of cycle i - d (before cycle 0: x0, "
            "the arm at rest where it starts)");
  t.number("q_noise_std", MPC_FIELD(plant.q_noise_std), 0, atLeast(0), "rad",
           "the standard deviation of Gaussian noise added to each measured q");
  t.number("v_noise_std", MPC_FIELD(plant.v_noise_std), 0, atLeast(0), "rad/s",
           "the standard deviation of Gaussian noise added to each measured v");
  t.integer("torque_delay_cycles", MPC_FIELD(plant.torque_delay_cycles), 0, 0, 10000, "cycles",
            "d: the torque computed in cycle i is applied in cycle i + d; 1 is a real robot's "
            "timing (the torque from cycle i's state lands a cycle later). Before the first one "
            "arrives the plant gets the warm-up solution's first torque");
  t.number("torque_noise_std", MPC_FIELD(plant.torque_noise_std), 0, atLeast(0), "N m",
           "the standard deviation of Gaussian noise added to each applied torque (after the "
           "delay); the sum is clamped to the motor limits again (not counted in "
           "`torque_saturation_fraction`)");
  t.integer("seed", MPC_FIELD(plant.seed), 0, 0, std::numeric_limits<int>::max(), "",
            "seeds the noise: std::mt19937_64, one stream for the sensing and one for the "
            "torque, so a run is deterministic per seed and switching one noise on leaves the "
            "other's draws as they were; the reference run without pushes draws the same noise, "
            "so the deviation is the pushes'");
  return t;
}

// ocp.weights, the paper's terms (problems/costs/paper_terms.h).
FieldTable<Config> paperWeightsTable(const Assembly& models) {
  FieldTable<Config> t;
  const auto weight = [&](const std::string& key, double CostWeights::*member, double fallback,
                          const std::string& doc) {
    t.number(key, [member](auto& c) -> auto& { return (*c.paper_weights).*member; }, fallback,
             atLeast(0), "", doc);
  };
  // An unset terminal weight is derived from the weight and dt after the read.
  const auto terminal = [&](const std::string& key, std::optional<double> CostWeights::*member,
                            const std::string& derived, const std::string& doc) {
    t.custom(described(key, derived, ">= 0", "", doc),
             [=](Params& p, Config& c) {
               if (p.has(key)) (*c.paper_weights).*member = p.number(key, 0, 0, kInf);
             },
             [=](const Config& c, nlohmann::json& j) {
               j[key] = ((*c.paper_weights).*member).value();
             });
  };
  weight("ee_tracking", &CostWeights::ee_tracking, 30,
         "weight of the end-effector tracking term in the running nodes from the cycle the task "
         "starts (`task.start_s`) on");
  weight("ee_tracking_terminal", &CostWeights::ee_tracking_terminal, 30,
         "the tracking weight in the terminal node from the task's start on (not scaled by dt: "
         "the authors set it so)");
  weight("ee_reaching", &CostWeights::ee_reaching, 1,
         "the tracking weight in the running nodes before the task starts (every node then "
         "targets its start point); 0 switches tracking off until the start");
  terminal("ee_reaching_terminal", &CostWeights::ee_reaching_terminal,
           "`10 ocp.dt_s` (derived)", "the terminal node's before the start");
  weight("state_reg", &CostWeights::state_reg, 0.01,
         "weight of the state regularisation in the running nodes");
  terminal("state_reg_terminal", &CostWeights::state_reg_terminal,
           "`state_reg ocp.dt_s` (derived)",
           "the state regularisation weight in the terminal node (the authors' OCP library "
           "scales every terminal weight by dt)");
  weight("torque_reg", &CostWeights::torque_reg, 1e-4,
         "weight of the torque regularisation around g(q) (running nodes only; the terminal "
         "node has no torque)");
  t.custom(described("state_w", "model's; the iiwa's `[20,20,20,10,10,10,10, 2,2,2,2,2,2,2]`",
                     ">= 0, nx = 2 nv entries", "",
                     "per-entry weights s of the state residual x - x_ref; required for a model "
                     "without defaults"),
           [&models](Params& p, Config& c) {
             if (!p.has("state_w")) fail(p.keyPath("state_w"), noModelDefault(c));
             c.paper_weights->state_w =
                 keys::nonNegativeVector(p, "state_w", Vec(), 2 * models.arm->nv());
           },
           [](const Config& c, nlohmann::json& j) { j["state_w"] = toJson(c.paper_weights->state_w); });
  t.custom(described("torque_w", "model's; else all `1`", ">= 0, nv entries", "",
                     "per-entry weights t of the torque residual u - g(q)"),
           [&models](Params& p, Config& c) {
             const int nv = models.arm->nv();
             c.paper_weights->torque_w = keys::nonNegativeVector(p, "torque_w", Vec::Ones(nv), nv);
           },
           [](const Config& c, nlohmann::json& j) {
             j["torque_w"] = toJson(c.paper_weights->torque_w);
           });
  weight("ee_orientation", &CostWeights::ee_orientation, 0,
         "weight of the end-effector orientation term w/2 |log(R_ref^T R_ee(q))|^2 (the SO(3) "
         "log, angle in [0, pi]) in every node, running (times dt) and terminal; 0 switches it "
         "off, and the site's rotation is then not computed");
  return t;
}

// ocp.costs, the open list: beside it ocp.weights may give only the model's
// scales state_w and torque_w (a model's defaults file does), which the
// entries default to.
std::vector<Cost> parseCostList(Params& o, const Config& c, const Assembly& models) {
  const int nv = models.arm->nv();
  const nlohmann::json& weights = o.raw("weights");
  Vec state_w, torque_w;
  if (!weights.is_null()) {
    Params w(weights, o.keyPath("weights"));
    for (const auto& item : weights.items())
      if (item.key() != "state_w" && item.key() != "torque_w")
        fail(w.keyPath(item.key()), "with ocp.costs, each term's weight is its entry's (e.g. "
                                    "{\"type\": \"ee_position\", \"weight\": 30})");
    state_w = keys::nonNegativeVector(w, "state_w", Vec(), 2 * nv);
    torque_w = keys::nonNegativeVector(w, "torque_w", Vec::Ones(nv), nv);
  }
  if (o.has("ee_orientation_ref"))
    fail(o.keyPath("ee_orientation_ref"),
         "with ocp.costs, it is the ee_orientation entry's reference");
  const nlohmann::json& list = o.raw("costs");
  if (!list.is_array())
    fail(o.keyPath("costs"),
         "must be an array of terms, each {\"type\": ..., \"weight\": ...} (got " + list.dump() +
             ")");
  const TermContext context{*models.dynamics, c.ocp.x_ref, c.ocp.dt_s, state_w, torque_w};
  std::vector<Cost> terms;
  for (size_t i = 0; i < list.size(); ++i) {
    Params entry(list[i], o.keyPath("costs") + "[" + std::to_string(i) + "]");
    terms.push_back(parseTerm(entry, context));
  }
  checkTermList(terms);
  return terms;
}

// ocp: the term list is ocp.costs, or the paper's terms of ocp.weights with
// ocp.ee_orientation_ref, made once every key is read.
FieldTable<Config> ocpTable(const Assembly& models) {
  FieldTable<Config> t;
  t.integer("horizon", MPC_FIELD(ocp.horizon), 5, 1, 1000, "nodes",
            "N, the number of running nodes");
  t.number("dt_s", MPC_FIELD(ocp.dt_s), 0.04, positiveUpTo(1), "s",
           "the OCP's time step; the look-ahead is N dt");
  t.custom(described("costs", "(unset: the terms of `ocp.weights`)", "", "",
                     "the OCP's cost as an open list of terms, each an object `{\"type\": ..., "
                     "\"name\": ..., \"weight\": ..., \"terminal_weight\": ..., <the type's "
                     "keys>}`, evaluated and summed in the list's order (see \"Cost terms\" "
                     "below). With `ocp.costs`, `ocp.weights` may hold only `state_w` and "
                     "`torque_w` (the model's scales, which the entries default to) and "
                     "`ocp.ee_orientation_ref` is the `ee_orientation` entry's `reference`; the "
                     "metrics echo the list"),
           [&models](Params& o, Config& c) {
             if (o.has("costs")) c.ocp.costs = parseCostList(o, c, models);
           },
           [](const Config& c, nlohmann::json& j) {
             if (c.paper_weights) return;
             nlohmann::json list = nlohmann::json::array();
             for (const Cost& term : c.ocp.costs) list.push_back(toJson(term));
             j["costs"] = list;
           });
  const FieldTable<Config> weights = paperWeightsTable(models);
  t.object(described("weights", "the paper's terms", "", "",
                     "the paper's OCP in short: the list `state_reg`, `ee_tracking` (type "
                     "`ee_position`), `torque_reg` and, when `ocp.weights.ee_orientation` > 0, "
                     "`ee_orientation`, with the weights below"),
           weights,
           [weights](Params& o, Config& c) {
             if (o.has("costs")) return;
             c.paper_weights.emplace();
             Params w = o.object("weights");
             weights.read(w, c);
             w.finish();
           },
           [weights](const Config& c, nlohmann::json& j) {
             if (c.paper_weights) j["weights"] = weights.write(c);
           });
  t.custom(described("ee_orientation_ref",
                     "the site's orientation at x_ref's configuration (derived; left out of the "
                     "metrics)",
                     "unit norm within 1e-6", "",
                     "R_ref, the site's orientation (world from site) that the orientation term "
                     "holds every node to, as a quaternion `[w, x, y, z]`, normalised. A task can "
                     "set each node's reference itself (the term's "
                     "`EeOrientation::Params::setReference`)"),
           [](Params& o, Config& c) {
             if (!c.paper_weights) return;  // the list's reads it as an error
             if (const auto q = keys::unitQuaternion(o, "ee_orientation_ref"))
               c.paper_weights->ee_orientation_ref = q->normalized();
           },
           // Only when set: unset it is the site's orientation at x_ref, and a
           // config may not spell a default as null.
           [](const Config& c, nlohmann::json& j) {
             if (!c.paper_weights) return;
             if (const auto& q = c.paper_weights->ee_orientation_ref)
               j["ee_orientation_ref"] = {q->w(), q->x(), q->y(), q->z()};
           });
  return t;
}

// The paper's terms, every weight resolved, once ocp's keys are read.
void makePaperTerms(Config& c, const Assembly& models) {
  if (!c.paper_weights) return;
  OcpSettings& s = c.ocp;
  CostWeights& cw = *c.paper_weights;
  cw.ee_reaching_terminal = cw.ee_reaching_terminal.value_or(10 * s.dt_s);
  cw.state_reg_terminal = cw.state_reg_terminal.value_or(cw.state_reg * s.dt_s);
  const Vec none;
  s.costs = paperTerms(cw, {*models.dynamics, s.x_ref, s.dt_s, none, none});
}

ControlBounds parseTorqueBounds(Params& t, const ArmModel& arm) {
  const nlohmann::json& limits = t.raw("limits_nm");
  t.finish();
  const int nv = arm.nv();
  ControlBounds bounds{arm.torqueLower(), arm.torqueUpper()};
  const std::string key = t.keyPath("limits_nm");
  if (!limits.is_null()) {
    if (!limits.is_array() || static_cast<int>(limits.size()) != nv)
      fail(key, "must be an array of " + std::to_string(nv) +
                    " limits, each a number or a [lower, upper] pair (got " + limits.dump() + ")");
    for (int i = 0; i < nv; ++i) {
      const nlohmann::json& e = limits[i];
      const std::string at = key + "[" + std::to_string(i) + "]";
      const bool pair = e.is_array() && e.size() == 2 && e[0].is_number() && e[1].is_number();
      if (!e.is_number() && !pair)
        fail(at, "must be a number or a [lower, upper] pair (got " + e.dump() + ")");
      bounds.lower[i] = pair ? e[0].get<double>() : -e.get<double>();
      bounds.upper[i] = pair ? e[1].get<double>() : e.get<double>();
      if (!std::isfinite(bounds.lower[i]) || !std::isfinite(bounds.upper[i]))
        fail(at, "must be finite (got " + e.dump() + ")");
      if (!pair && !(bounds.upper[i] > 0)) fail(at, "must be > 0 (got " + e.dump() + ")");
      if (!(bounds.lower[i] <= bounds.upper[i]))
        fail(at, "needs lower <= upper (got " + e.dump() + ")");
    }
  }
  return bounds;
}

// The torque bounds are no residual family (a box on u, problems/control_bounds.h)
// but are spelled like one.
const char* const kTorqueType = "torque";

// The constraints list: entries {"type": ..., <its keys>}, each type at most once.
void parseConstraintList(const nlohmann::json& list, const std::string& key, Config& c,
                         const ArmModel& arm) {
  const std::string types = constraintTypes().joinedNames() + ", " + kTorqueType;
  std::vector<std::string> seen;
  for (size_t i = 0; i < list.size(); ++i) {
    Params entry(list[i], key + "[" + std::to_string(i) + "]");
    if (!entry.has("type")) fail(entry.keyPath("type"), "is required (one of " + types + ")");
    const std::string type = entry.string("type", "");
    if (std::find(seen.begin(), seen.end(), type) != seen.end())
      fail(entry.keyPath("type"), "'" + type + "' is given twice (one entry per type)");
    seen.push_back(type);
    if (type == kTorqueType) {
      c.ocp.control_bounds = parseTorqueBounds(entry, arm);
    } else if (const ConstraintType* family = constraintTypes().find(type)) {
      c.ocp.constraints.push_back({family->name, family->parse(entry, arm, true)});
    } else {
      fail(entry.keyPath("type"), "unknown constraint type '" + type + "' (valid: " + types + ")");
    }
  }
  sortFamilies(c.ocp.constraints);
}

// The constraints as a list, or in the object spelling (constraints.<type>).
void parseConstraints(Params& p, Config& c, const ArmModel& arm) {
  const std::string key = p.keyPath("constraints");
  const nlohmann::json& constraints = p.raw("constraints");
  if (constraints.is_array()) return parseConstraintList(constraints, key, c, arm);
  if (!constraints.is_null() && !constraints.is_object())
    fail(key, "must be a list of entries, each {\"type\": ...} (got " + constraints.dump() + ")");
  Params k = p.object("constraints");
  Params t = k.object(kTorqueType);
  const bool torque = t.boolean("enabled", false);
  const ControlBounds bounds = parseTorqueBounds(t, arm);
  if (torque) c.ocp.control_bounds = bounds;
  for (const ConstraintType& type : constraintTypes().entries())
    if (auto residual = parseFamilyKey(type, k, arm))
      c.ocp.constraints.push_back({type.name, std::move(residual)});
  k.finish();
}

// The closed loop evaluates the constraints at the plant's sites of the same names.
void checkPlantSites(const Config& c, const Assembly& models) {
  const mjModel *ocp = models.arm->mj(), *plant = models.plant_arm->mj();
  for (const ConstraintFamily& f : c.ocp.constraints)
    for (const SiteRequest& s : f.residual->sites()) {
      const std::string name = mj_id2name(ocp, mjOBJ_SITE, s.site);
      if (mj_name2id(plant, mjOBJ_SITE, name.c_str()) < 0)
        fail("plant.model", c.plant.model + " has no site named '" + name +
                                "', which constraints." + f.name + " reads");
    }
}

// The constraints' echo: the object spelling, every type with `enabled`.
nlohmann::json constraintsJson(const Config& c) {
  nlohmann::json j = toJson(c.ocp.constraints);
  const ControlBounds& b = c.ocp.control_bounds;
  if (!b.enabled()) {
    j[kTorqueType] = {{"enabled", false}};
    return j;
  }
  nlohmann::json limits = nlohmann::json::array();
  for (int i = 0; i < b.lower.size(); ++i) limits.push_back({b.lower[i], b.upper[i]});
  j[kTorqueType] = {{"enabled", true}, {"limits_nm", limits}};
  return j;
}

// Inside the joint ranges; the regularisation's reference x_ref = (q0, 0),
// as the paper's.
void readInitialQ(Params& p, Config& c, const ArmModel& arm) {
  const int nv = arm.nv();
  if (!p.has("initial_q")) fail("initial_q", noModelDefault(c));
  c.initial_q = vector(p, "initial_q", Vec(), nv);
  const mjModel* m = arm.mj();
  for (int j = 0; j < m->njnt; ++j) {
    const double* range = m->jnt_range + 2 * j;
    const double q = c.initial_q[m->jnt_dofadr[j]];
    if (m->jnt_limited[j] && !(q >= range[0] && q <= range[1]))
      fail("initial_q[" + std::to_string(m->jnt_dofadr[j]) + "]",
           "outside the joint's range [" + show(range[0]) + ", " + show(range[1]) + "] (got " +
               show(q) + ")");
  }
  c.ocp.x_ref = Vec::Zero(2 * nv);
  c.ocp.x_ref.head(nv) = c.initial_q;
}

// The scored window must be inside the run and hold a control cycle, scored
// as the metrics score them.
void checkTaskWindow(Params& t, Config& c) {
  const TaskConfig& task = c.task;
  if (!(task.score_from_s < c.duration_s))
    fail(t.keyPath("score_from_s"),
         "must be < duration_s = " + show(c.duration_s) + " (got " + show(task.score_from_s) + ")");
  if (!(task.score_to_s > task.score_from_s))
    fail(t.keyPath("score_to_s"), "must be > task.score_from_s = " + show(task.score_from_s) +
                                      " (got " + show(task.score_to_s) + ")");
  const double cycle_s = c.plant.timestep_s;
  const long cycles = cycleCount(c.duration_s, cycle_s);
  if (cycles < 1)
    fail("duration_s", "shorter than one control cycle, the model's timestep " + show(cycle_s) +
                           " s (got " + show(c.duration_s) + ")");
  const size_t n = static_cast<size_t>(cycles);
  if (std::min(cycleAt(task.score_to_s, cycle_s), n) <=
      std::min(cycleAt(task.score_from_s, cycle_s), n))
    fail(t.keyPath("score_to_s"), "the scored window from " + show(task.score_from_s) +
                                      " s holds no control cycle of " + show(cycle_s) + " s");
}

FieldTable<Config> taskTable(const std::string& base_dir) {
  FieldTable<Config> t;
  t.custom(described("type", "model's; else `\"circle\"`", "a registered task type", "",
                     "the task (`mpcbench list`), each with keys of its own (\"Tasks\" below), "
                     "whose defaults are the model's for that type. A key of another type is an "
                     "unknown key"),
           [=](Params& p, Config& c) {
             c.task.type = p.string("type", c.task.type);
             try {
               c.task.motion = makeTask(c.task.type, p, base_dir);
             } catch (const std::invalid_argument& e) {
               // The type's own keys name themselves; an unknown type is the key's.
               const std::string what = e.what();
               if (what.rfind("unknown task type", 0) == 0) fail(p.keyPath("type"), what);
               throw;
             }
           },
           [](const Config& c, nlohmann::json& j) {
             j["type"] = c.task.type;
             j.update(c.task.motion->keys());
           });
  t.number("start_s", MPC_FIELD(task.start_s), 2.0, atLeast(0), "s",
           "when the task starts; before it the nodes target its start point (its position at "
           "0) with the reaching weights, after it the task with the tracking weights, as "
           "`task.schedule` says");
  t.number("score_from_s", MPC_FIELD(task.score_from_s),
           {"`task.start_s`, or 0 when the run ends before it (derived)",
            [](const Config& c) { return c.task.start_s < c.duration_s ? c.task.start_s : 0.0; }},
           atLeast(0), "s", "start of the scored window; must be < `duration_s`");
  t.number("score_to_s", MPC_FIELD(task.score_to_s),
           {"`duration_s`", [](const Config& c) { return c.duration_s; }}, atLeast(0), "s",
           "end of the scored window; must be > `task.score_from_s`. A window past the end of "
           "the run is cut at `duration_s` (the metrics record the window used in "
           "`scored_window_s`)");
  t.choice("schedule", MPC_FIELD(task.schedule), Schedule::Authors,
           {{kSchedules[0], Schedule::Authors}, {kSchedules[1], Schedule::PerNode}},
           "`\"authors\"`: the phase is the cycle's (at cycle time t < `start_s` every node "
           "reaches for the start point; from the cycle at `start_s` on running node k targets "
           "the task at t + k dt), and the terminal node takes running node N-1's target. "
           "`\"per_node\"`: node k takes the phase and target of its own time t + k dt, the "
           "terminal node t + N dt (this suite before it followed the authors)");
  return t;
}

FieldTable<Push> pushTable() {
  FieldTable<Push> t;
  t.number("start_s", &Push::start_s, 0, atLeast(0), "s", "when the push starts");
  t.number("duration_s", &Push::duration_s, 1.0, positiveUpTo(kInf), "s",
           "how long it lasts; it acts on the cycles with start_s <= t < start_s + duration_s. "
           "Overlapping pushes add up");
  t.custom({"force_n", nlohmann::json::array({0, 0, 0}), "", "N",
            "the force, world frame, applied at the body's centre of mass (MuJoCo's "
            "`xfrc_applied`), no torque",
            ""},
           [](Params& p, Push& push) { push.force_n = vector(p, "force_n", push.force_n, 3); },
           [](const Push& push, nlohmann::json& j) { j["force_n"] = toJson(push.force_n); });
  return t;
}

// The pushes (the defaults too) must fit the run; the circle has none.
void checkPushes(Params& d, Config& c) {
  const std::vector<Push>& pushes = c.disturbance.pushes;
  for (size_t i = 0; i < pushes.size(); ++i) {
    const Push& push = pushes[i];
    if (push.start_s + push.duration_s > c.duration_s)
      fail(d.keyPath("pushes") + "[" + std::to_string(i) + "]",
           "push from " + show(push.start_s) + " s to " + show(push.start_s + push.duration_s) +
               " s is outside the run (duration_s = " + show(c.duration_s) + ")");
  }
  if (c.scenario == "circle" && !pushes.empty())
    fail(d.keyPath("pushes"), "scenario 'circle' has no pushes (use scenario 'disturbance')");
}

FieldTable<Config> disturbanceTable(const Assembly& models) {
  FieldTable<Config> t;
  t.custom(described("body",
                     "model's (the iiwa's and the Panda's `\"link7\"`, the UR5e's "
                     "`\"wrist_3_link\"`); else the body of `ee_site`",
                     "a body of `plant.model`", "",
                     "the body the pushes act on (not the world body)"),
           [&models](Params& d, Config& c) {
             // Without a default of the model's, the pushes act where the tracked site is.
             const mjModel* ocp_model = models.arm->mj();
             const char* site_body =
                 mj_id2name(ocp_model, mjOBJ_BODY, ocp_model->site_bodyid[models.arm->eeSite()]);
             std::string& name = c.disturbance.body;
             name = d.string("body", site_body ? site_body : "");
             // The plant is what is pushed.
             const int body = mj_name2id(models.plant_arm->mj(), mjOBJ_BODY, name.c_str());
             if (body < 0)
               fail(d.keyPath("body"), "no body named '" + name + "' in " + c.plant.model);
             if (body == 0)
               fail(d.keyPath("body"), "'" + name + "' is the world body: it cannot be pushed");
           },
           [](const Config& c, nlohmann::json& j) { j["body"] = c.disturbance.body; });
  static const FieldTable<Push> push = pushTable();
  t.list(described("pushes",
                   "`[]` for `circle`; for `disturbance` the four pushes of `disturbance.json`",
                   "", "",
                   "an array of pushes `{start_s, duration_s, force_n}`; each must lie inside "
                   "the run"),
         push,
         [](Params& d, Config& c) {
           const nlohmann::json& pushes = d.raw("pushes");
           std::vector<Push>& out = c.disturbance.pushes;
           if (pushes.is_null()) {
             out = c.scenario == "disturbance" ? defaultPushes() : std::vector<Push>{};
             return;
           }
           if (!pushes.is_array())
             fail(d.keyPath("pushes"), "must be an array of pushes (got " + pushes.dump() + ")");
           out.clear();
           for (size_t i = 0; i < pushes.size(); ++i)
             out.push_back(push.read(pushes[i], d.keyPath("pushes") + "[" + std::to_string(i) + "]"));
         },
         [](const Config& c, nlohmann::json& j) {
           j["pushes"] = nlohmann::json::array();
           for (const Push& p : c.disturbance.pushes) j["pushes"].push_back(push.write(p));
         });
  return t;
}

FieldTable<Config> budgetTable() {
  FieldTable<Config> t;
  t.choice("mode", MPC_FIELD(solver.budget.mode), BudgetMode::Iterations,
           {{kBudgetModes[0], BudgetMode::Iterations},
            {kBudgetModes[1], BudgetMode::WallClock},
            {kBudgetModes[2], BudgetMode::EqualCompute}},
           "how a cycle's solve is budgeted (\"The control cycle\" below)");
  t.integer("iterations", MPC_FIELD(solver.budget.iterations), 8, 1, 1000000, "iterations",
            "per cycle: the count (`iterations`), the cap (`wall_clock`). Unused by "
            "`equal_compute`");
  t.number("wall_us", MPC_FIELD(solver.budget.wall_us), 1000, positiveUpTo(1e7), "us",
           "the per-cycle deadline (`wall_clock`, `equal_compute`), and in `equal_compute` the "
           "time the count is fitted to. Unused by `iterations`");
  t.number("tolerance", MPC_FIELD(solver.budget.tolerance), 0, atLeast(0), "",
           "stop a cycle's solve early when the gradient norm |dJ/dU| (Ipopt: its KKT error) "
           "<= tolerance; 0 never stops early");
  return t;
}

FieldTable<Config> solverTable() {
  FieldTable<Config> t;
  t.custom({"name", "agd", "a registered solver (`mpcbench list`)", "", "the solver", ""},
           [](Params& s, Config& c) { c.solver.name = keys::oneOf(s, "name", "agd", solverTypes()).name; },
           [](const Config& c, nlohmann::json& j) { j["name"] = c.solver.name; });
  t.custom({"params", nlohmann::json::object(), "the solver's (below)", "",
            "passed to the solver, whose defaults fill the rest (AGD's are the paper's); the "
            "metrics record the solver's full parameter set",
            ""},
           [](Params& s, Config& c) {
             const nlohmann::json& params = s.raw("params");
             if (!params.is_null() && !params.is_object())
               fail(s.keyPath("params"), "must be an object (got " + params.dump() + ")");
             // The solver checks its own keys, and its parameters() fill in the defaults.
             c.solver.params =
                 makeSolver(c.solver.name, params.is_null() ? nlohmann::json::object() : params)
                     ->parameters();
           },
           [](const Config& c, nlohmann::json& j) { j["params"] = c.solver.params; });
  t.section("budget", budgetTable());
  t.boolean("feedback", MPC_FIELD(solver.feedback), false,
            "apply u0 + K0 (x - x0) with the solver's feedback gains (DDP has them; ignored for "
            "solvers without gains). See \"The control cycle\" for when the term is non-zero");
  t.integer("warmup_iterations", MPC_FIELD(solver.warmup_iterations), 10000, 0, 10000000,
            "iterations", "the warm-up solve before the loop; 0 skips it");
  t.number("warmup_tolerance", MPC_FIELD(solver.warmup_tolerance), 1e-8, atLeast(0), "",
           "the warm-up stops when the gradient norm <= this");
  return t;
}

// Every key of a config, in the order they are read: a row may read those
// above it (the plant after the model, the terms after initial_q).
//
// The rows check keys against the models, loaded into `models` as the keys
// that name them are read (model and ee_site, plant.model, provider) and
// dropped when the reading ends: a Config holds settings only, and a run's
// models are assemble(config)'s (harness/loop/assembly.h says why). The checks
// read names, sizes, joint ranges and kinematics, which the plant's edits and
// ocp_mass_scale leave alone, so these models stay unedited. Writing and the
// docs read no model.
FieldTable<Config> configTable(const std::string& base_dir, Assembly& models) {
  FieldTable<Config> t;
  t.text("label", MPC_FIELD(label), std::string(),
         "names a variant of a study (e.g. `suite-v1`); REPORT.md's main tables take the runs "
         "without one, its variant tables group the others by it");
  t.custom({"scenario", "circle", describeChoice(scenarios().names()), "",
            "selects the default of `disturbance.pushes` (none for `circle`, which must have no "
            "pushes, and for the constrained ones); REPORT.md has a section per scenario. "
            "`circle-wall.json` and `circle-joint-limit.json` are the circle with the "
            "constraints below",
            ""},
           [](Params& p, Config& c) {
             c.scenario = keys::oneOf(p, "scenario", "circle", scenarios()).name;
           },
           [](const Config& c, nlohmann::json& j) { j["scenario"] = c.scenario; });
  t.number("duration_s", MPC_FIELD(duration_s), 17.0, positiveUpTo(3600), "s",
           "simulated time; the run has `duration_s / timestep` control cycles");
  t.custom(described("model",
                     "the repository's `problems/models/iiwa14_authors.xml` (the authors' URDF "
                     "parameters)",
                     "", "path",
                     "the MuJoCo model of the OCP's dynamics and, unless `plant.model` names "
                     "another, of the plant; a relative path resolves against the config file's "
                     "directory. Resolved to an absolute path in the metrics. "
                     "`problems/models/iiwa14.xml` is the alternative parameter set (MuJoCo "
                     "Menagerie's inertials, the same kinematics); `panda.xml` and `ur5e.xml` "
                     "are the other arms (`mpcbench list`). The model's defaults file, NAME.json "
                     "beside NAME.xml, gives the defaults marked \"model's\" (\"Model "
                     "defaults\")"),
           [=](Params& p, Config& c) { c.model = resolvePath(p.string("model", kDefaultModel), base_dir); },
           [](const Config& c, nlohmann::json& j) { j["model"] = c.model; });
  t.custom({"ee_site", "ee", "a site of `model`", "",
            "the model's site the OCP tracks and the metrics score: `\"ee\"` is the authors' "
            "contact point, link7 + (0, 0, 0.04); `iiwa14.xml` also has `\"tool_tip\"` at (0, 0, "
            "0.09), the point this suite tracked before it followed the authors. It is the default "
            "`site` of the `ee_position` and `ee_orientation` terms and of the `ee_half_spaces` "
            "planes",
            ""},
           [&models](Params& p, Config& c) {
             c.ee_site = p.string("ee_site", "ee");
             try {
               models.arm = ArmModel::load(c.model, c.ee_site);
             } catch (const std::exception& e) {
               fail(p.keyPath("model"), e.what());
             }
           },
           [](const Config& c, nlohmann::json& j) { j["ee_site"] = c.ee_site; });
  t.section("plant", plantTable(base_dir, models));
  t.custom({"provider", "analytic", describeChoice(dynamicsProviders().names()), "",
            "the OCP's dynamics provider: `\"analytic\"` (exact derivatives) or `\"mujoco-fd\"` "
            "(MuJoCo with finite differences). The plant is always MuJoCo",
            ""},
           [&models](Params& p, Config& c) {
             const DynamicsProviderType& provider =
                 keys::oneOf(p, "provider", "analytic", dynamicsProviders());
             c.provider = provider.name;
             try {
               models.dynamics = provider.make(models.arm);
             } catch (const std::exception& e) {
               fail(p.keyPath("provider"), e.what());
             }
           },
           [](const Config& c, nlohmann::json& j) { j["provider"] = c.provider; });
  t.custom(described("initial_q",
                     "model's; the iiwa's is the paper's q0 `[0, 1.0472, 0, -1.1345, 0.2, "
                     "0.7854, 0]`",
                     "inside the joint ranges", "rad",
                     "the plant's initial configuration (velocity 0); required for a model "
                     "without defaults. Also the regularisation reference: x_ref = (initial_q, 0)"),
           [&models](Params& p, Config& c) { readInitialQ(p, c, *models.arm); },
           [](const Config& c, nlohmann::json& j) { j["initial_q"] = toJson(c.initial_q); });
  t.section("ocp", ocpTable(models),
            [&models](Params&, Config& c) { makePaperTerms(c, models); });
  t.custom(described("constraints", "`[]` (none)", "", "",
                     "the OCP's constraints, a list of entries `{\"type\": ..., <the type's "
                     "keys>}`, each type at most once and in any order (rows follow the "
                     "registry's order): \"Constraint entries\" below"),
           [&models](Params& p, Config& c) {
             parseConstraints(p, c, *models.arm);
             checkPlantSites(c, models);
           },
           [](const Config& c, nlohmann::json& j) { j["constraints"] = constraintsJson(c); });
  t.section("task", taskTable(base_dir), checkTaskWindow);
  t.section("disturbance", disturbanceTable(models), checkPushes);
  t.section("solver", solverTable());
  return t;
}

}  // namespace

Config parseConfig(const nlohmann::json& config_doc, const std::string& base_dir) {
  try {
    // The model's defaults file under the document (a `model` that is not a
    // string is an error the parse below reports).
    const nlohmann::json model = config_doc.is_object()
                                     ? config_doc.value("model", nlohmann::json(kDefaultModel))
                                     : nlohmann::json();
    const nlohmann::json doc =
        model.is_string()
            ? withModelDefaults(config_doc, resolvePath(model.get<std::string>(), base_dir))
            : config_doc;
    Params p(doc, "");
    Config c;
    Assembly models;
    configTable(base_dir, models).read(p, c);
    p.finish();
    return c;
  } catch (const std::invalid_argument& e) {
    // Params and the solvers throw std::invalid_argument with the key path first.
    throw InputError(e.what());
  }
}

nlohmann::json toJson(const Config& c) {
  Assembly none;
  return configTable("", none).write(c);
}

std::vector<FieldDoc> configKeyDocs() {
  Assembly none;
  return configTable("", none).docs();
}

std::string configKeyTable() {
  std::string table =
      "| key | default | range | unit | meaning |\n"
      "|---|---|---|---|---|\n";
  for (const FieldDoc& f : configKeyDocs())
    table += markdownRow({"`" + f.key + "`", defaultCell(f), f.range, f.unit, f.doc + "."});
  return table;
}

namespace {
// One step of a --set key path: an object's key, or (index >= 0) a list's entry.
struct PathStep {
  std::string key;
  long index = -1;
};

// "a.b[2].c" as a, b, [2], c; nothing when malformed.
std::vector<PathStep> splitKeyPath(const std::string& key) {
  std::vector<PathStep> steps;
  size_t i = 0;
  while (true) {
    const size_t name_end = key.find_first_of(".[", i);
    const std::string name = key.substr(i, name_end - i);
    if (name.empty()) return {};
    steps.push_back({name});
    if (name_end == std::string::npos) return steps;
    i = name_end;
    while (i < key.size() && key[i] == '[') {
      const size_t close = key.find(']', i);
      const std::string digits = close == std::string::npos ? "" : key.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.size() > 6 ||
          digits.find_first_not_of("0123456789") != std::string::npos)
        return {};
      steps.push_back({"", std::stol(digits)});
      i = close + 1;
    }
    if (i == key.size()) return steps;
    if (key[i] != '.') return {};
    ++i;
  }
}
}  // namespace

std::string applyOverride(nlohmann::json& doc, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  const std::string key = assignment.substr(0, eq);
  const std::vector<PathStep> steps =
      eq == std::string::npos ? std::vector<PathStep>{} : splitKeyPath(key);
  if (steps.empty())
    throw InputError("--set '" + assignment +
                     "': expected key.path=value (a list's entry as key[i])");
  // The key and a bare-string value end up in error messages and result files
  // as JSON text, whose writer throws on bytes that are not UTF-8.
  try {
    (void)nlohmann::json(assignment).dump();
  } catch (const nlohmann::json::type_error&) {
    throw InputError("--set: not valid UTF-8");
  }
  const std::string text = assignment.substr(eq + 1);
  nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
  if (value.is_discarded()) value = text;

  // Objects on the path are made when missing; a list's entry must exist.
  nlohmann::json* node = &doc;
  std::string walked;
  for (const PathStep& step : steps) {
    if (step.index < 0) {
      if (node->is_null()) *node = nlohmann::json::object();
      if (!node->is_object())
        throw InputError("--set " + key + ": " + walked + " is not an object");
      node = &(*node)[step.key];
      walked += (walked.empty() ? "" : ".") + step.key;
    } else {
      if (!node->is_array()) throw InputError("--set " + key + ": " + walked + " is not a list");
      if (step.index >= static_cast<long>(node->size()))
        throw InputError("--set " + key + ": " + walked + " has " + std::to_string(node->size()) +
                         " entries (no [" + std::to_string(step.index) + "])");
      node = &(*node)[static_cast<size_t>(step.index)];
      walked += "[" + std::to_string(step.index) + "]";
    }
  }
  *node = value;
  return key;
}

Config loadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::ifstream in(path);
  if (!fs::is_regular_file(path, ec) || !in) throw InputError(path + ": cannot be read");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    // Drop nlohmann's "[json.exception.parse_error.101] " tag: the position is what helps.
    std::string what = e.what();
    what = what.substr(what.find(']') + 2);
    throw InputError(path + ": malformed JSON: " + what);
  }
  if (!doc.is_object()) throw InputError(path + ": must hold a JSON object");
  std::vector<std::string> set_keys;
  try {
    for (const auto& o : overrides) set_keys.push_back(applyOverride(doc, o));
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  try {
    return parseConfig(doc, fs::path(path).parent_path().string());
  } catch (const InputError& e) {
    std::string what = e.what();
    for (const auto& key : set_keys) {
      const bool from_set = what.rfind(key, 0) == 0 && what.size() > key.size() &&
                            std::string(":.[").find(what[key.size()]) != std::string::npos;
      if (from_set) {
        what = "--set " + what;
        break;
      }
    }
    throw InputError(path + ": " + what);
  }
}

}  // namespace mpc
