#include "harness/config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "problems/keys.h"
#include "harness/model_defaults.h"
#include "harness/plant.h"
#include "problems/costs/terms.h"
#include "problems/params.h"
#include "solvers/registry.h"

namespace mpc {

namespace {

const double kInf = std::numeric_limits<double>::infinity();
const char* const kDefaultModel = MPC_SOURCE_DIR "/problems/models/iiwa14_authors.xml";
const char* const kBudgetModes[] = {"iterations", "wall_clock", "equal_compute"};
const char* const kSchedules[] = {"authors", "per_node"};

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

template <size_t N>
std::string joined(const char* const (&names)[N]) {
  std::string s;
  for (const char* n : names) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

template <size_t N>
std::string oneOf(Params& p, const std::string& key, const std::string& fallback,
                  const char* const (&names)[N], const std::string& what) {
  const std::string value = p.string(key, fallback);
  for (const char* n : names)
    if (value == n) return value;
  fail(p.keyPath(key), "unknown " + what + " '" + value + "' (valid: " + joined(names) + ")");
}

using keys::positive;
using keys::vector;

nlohmann::json toJson(const Eigen::Ref<const Eigen::VectorXd>& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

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

// The plant, after the OCP's model is loaded (the plant defaults to it) and
// before the dynamics provider is made (ocp_mass_scale edits the OCP's model).
void parsePlant(Params& p, const std::string& base_dir, Config& c) {
  Params o = p.object("plant");
  PlantConfig& plant = c.plant;
  const std::string model_key = o.keyPath("model");
  plant.model = o.has("model") ? resolvePath(o.string("model", ""), base_dir) : c.model;
  std::shared_ptr<const ArmModel> base = c.arm;
  if (plant.model != c.model) {
    try {
      base = ArmModel::load(plant.model, c.ee_site);
    } catch (const std::exception& e) {
      fail(model_key, e.what());
    }
    const mjModel *ocp = c.arm->mj(), *own = base->mj();
    if (own->nv != ocp->nv)
      fail(model_key, plant.model + " has " + std::to_string(own->nv) + " dofs, model " +
                          c.model + " " + std::to_string(ocp->nv));
    // One control cycle is one plant step and one step of the OCP's model's clock.
    if (own->opt.timestep != ocp->opt.timestep)
      fail(model_key, plant.model + " has timestep " + show(own->opt.timestep) + " s, model " +
                          c.model + " " + show(ocp->opt.timestep) + " s");
  }
  const int nv = c.arm->nv();
  // One control cycle is one plant step and one step of the OCP's model's
  // clock, so a new timestep retimes both models; the OCP's dt_s and horizon
  // stay. The lower bound keeps a run's cycle records in memory.
  const double model_dt = c.arm->mj()->opt.timestep;
  plant.timestep_s = o.number("timestep_s", model_dt, 1e-5, 0.1);
  const bool retimed = plant.timestep_s != model_dt;
  plant.payload_kg = o.number("payload_kg", plant.payload_kg, 0, 1000);
  plant.payload_offset_m = vector(o, "payload_offset_m", plant.payload_offset_m, 3);
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(plant.payload_offset_m[i]) <= 10))
      fail(o.keyPath("payload_offset_m") + "[" + std::to_string(i) + "]",
           "must be in [-10, 10] (got " + show(plant.payload_offset_m[i]) + ")");
  plant.frictionloss = perDof(o, "frictionloss", nv);
  plant.damping = perDof(o, "damping", nv);
  plant.armature = perDof(o, "armature", nv);
  plant.ocp_mass_scale = positive(o, "ocp_mass_scale", plant.ocp_mass_scale, 100);
  plant.measurement_delay_cycles =
      o.integer("measurement_delay_cycles", plant.measurement_delay_cycles, 0, 10000);
  plant.q_noise_std = o.number("q_noise_std", plant.q_noise_std, 0, kInf);
  plant.v_noise_std = o.number("v_noise_std", plant.v_noise_std, 0, kInf);
  plant.torque_delay_cycles = o.integer("torque_delay_cycles", plant.torque_delay_cycles, 0, 10000);
  plant.torque_noise_std = o.number("torque_noise_std", plant.torque_noise_std, 0, kInf);
  plant.seed = o.integer("seed", plant.seed, 0, std::numeric_limits<int>::max());
  o.finish();

  // Unedited, the plant shares the model it was loaded as.
  const bool edited = retimed || plant.payload_kg > 0 || (plant.frictionloss.array() > 0).any() ||
                      (plant.damping.array() > 0).any() || (plant.armature.array() > 0).any();
  c.plant_arm = base;
  if (edited) {
    const int body = base->mj()->site_bodyid[base->eeSite()];
    c.plant_arm = editedArm(*base, [&](mjModel* m) {
      m->opt.timestep = plant.timestep_s;
      if (plant.payload_kg > 0) addPointMass(m, body, plant.payload_kg, plant.payload_offset_m);
      for (int k = 0; k < nv; ++k) {
        m->dof_frictionloss[k] += plant.frictionloss[k];
        m->dof_damping[k] += plant.damping[k];
        m->dof_armature[k] += plant.armature[k];
      }
    });
  }
  if (plant.ocp_mass_scale != 1 || retimed)
    c.arm = editedArm(*c.arm, [&](mjModel* m) {
      m->opt.timestep = plant.timestep_s;
      if (plant.ocp_mass_scale != 1) scaleMasses(m, plant.ocp_mass_scale);
    });
}

// A key a model must give a value for, from its defaults file or the config.
std::string noModelDefault(const Config& c) {
  return "required: no default for the model " + c.model + " (its defaults file " +
         modelDefaultsPath(c.model) + " has none, configs/README.md \"Model defaults\")";
}

void parseModel(Params& p, const std::string& base_dir, Config& c) {
  c.model = resolvePath(p.string("model", kDefaultModel), base_dir);
  c.ee_site = p.string("ee_site", c.ee_site);
  try {
    c.arm = ArmModel::load(c.model, c.ee_site);
  } catch (const std::exception& e) {
    fail(p.keyPath("model"), e.what());
  }
  parsePlant(p, base_dir, c);
  const DynamicsProviderType& provider =
      keys::oneOf(p, "provider", c.provider, dynamicsProviders());
  c.provider = provider.name;
  try {
    c.dynamics = provider.make(c.arm);
  } catch (const std::exception& e) {
    fail(p.keyPath("provider"), e.what());
  }
}

// ocp.weights, the paper's terms (problems/costs/paper_terms.h), every
// weight resolved.
CostWeights parsePaperWeights(Params& o, const Config& c) {
  Params w = o.object("weights");
  CostWeights cw;
  cw.ee_tracking = w.number("ee_tracking", cw.ee_tracking, 0, kInf);
  cw.ee_tracking_terminal = w.number("ee_tracking_terminal", cw.ee_tracking_terminal, 0, kInf);
  cw.ee_reaching = w.number("ee_reaching", cw.ee_reaching, 0, kInf);
  if (w.has("ee_reaching_terminal"))
    cw.ee_reaching_terminal = w.number("ee_reaching_terminal", 0, 0, kInf);
  cw.state_reg = w.number("state_reg", cw.state_reg, 0, kInf);
  if (w.has("state_reg_terminal"))
    cw.state_reg_terminal = w.number("state_reg_terminal", 0, 0, kInf);
  cw.torque_reg = w.number("torque_reg", cw.torque_reg, 0, kInf);
  cw.ee_orientation = w.number("ee_orientation", cw.ee_orientation, 0, kInf);
  const int nv = c.arm->nv();
  if (!w.has("state_w")) fail(w.keyPath("state_w"), noModelDefault(c));
  cw.state_w = keys::nonNegativeVector(w, "state_w", Vec(), 2 * nv);
  cw.torque_w = keys::nonNegativeVector(w, "torque_w", Vec::Ones(nv), nv);
  w.finish();
  // Normalised: the key's own check leaves it within 1e-6 of unit norm.
  if (const auto q = keys::unitQuaternion(o, "ee_orientation_ref"))
    cw.ee_orientation_ref = q->normalized();
  cw.ee_reaching_terminal = cw.ee_reaching_terminal.value_or(10 * c.ocp.dt_s);
  cw.state_reg_terminal = cw.state_reg_terminal.value_or(cw.state_reg * c.ocp.dt_s);
  return cw;
}

// ocp.costs, the open list: beside it ocp.weights may give only the model's
// scales state_w and torque_w (a model's defaults file does), which the
// entries default to.
std::vector<Cost> parseCostList(Params& o, const Config& c) {
  const int nv = c.arm->nv();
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
  const TermContext context{*c.dynamics, c.ocp.x_ref, c.ocp.dt_s, state_w, torque_w};
  std::vector<Cost> terms;
  for (size_t i = 0; i < list.size(); ++i) {
    Params entry(list[i], o.keyPath("costs") + "[" + std::to_string(i) + "]");
    terms.push_back(parseTerm(entry, context));
  }
  checkTermList(terms);
  return terms;
}

// After initial_q: the terms regularise towards x_ref.
void parseOcp(Params& p, Config& c) {
  Params o = p.object("ocp");
  OcpSettings& s = c.ocp;
  s.horizon = o.integer("horizon", s.horizon, 1, 1000);
  s.dt_s = positive(o, "dt_s", s.dt_s, 1.0);
  if (o.has("costs")) {
    s.costs = parseCostList(o, c);
  } else {
    c.paper_weights = parsePaperWeights(o, c);
    const Vec none;
    s.costs = paperTerms(*c.paper_weights, {*c.dynamics, s.x_ref, s.dt_s, none, none});
  }
  o.finish();
}

// The torque bounds, the OCP's control bounds: the model's ctrlrange or per
// joint a symmetric limit l (> 0, the bound [-l, l]) or a pair [lower, upper]
// in limits_nm, checked also when off.
ControlBounds parseTorqueBounds(Params& t, const Config& c) {
  const nlohmann::json& limits = t.raw("limits_nm");
  t.finish();
  const int nv = c.arm->nv();
  ControlBounds bounds{c.arm->torqueLower(), c.arm->torqueUpper()};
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
void parseConstraintList(const nlohmann::json& list, const std::string& key, Config& c) {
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
      c.ocp.control_bounds = parseTorqueBounds(entry, c);
    } else if (const ConstraintType* family = constraintTypes().find(type)) {
      c.ocp.constraints.push_back({family->name, family->parse(entry, *c.arm, true)});
    } else {
      fail(entry.keyPath("type"), "unknown constraint type '" + type + "' (valid: " + types + ")");
    }
  }
  sortFamilies(c.ocp.constraints);
}

// The constraints as a list, or in the object spelling (constraints.<type>).
void parseConstraints(Params& p, Config& c) {
  const std::string key = p.keyPath("constraints");
  const nlohmann::json& constraints = p.raw("constraints");
  if (constraints.is_array()) return parseConstraintList(constraints, key, c);
  if (!constraints.is_null() && !constraints.is_object())
    fail(key, "must be a list of entries, each {\"type\": ...} (got " + constraints.dump() + ")");
  Params k = p.object("constraints");
  Params t = k.object(kTorqueType);
  const bool torque = t.boolean("enabled", false);
  const ControlBounds bounds = parseTorqueBounds(t, c);
  if (torque) c.ocp.control_bounds = bounds;
  for (const ConstraintType& type : constraintTypes().entries())
    if (auto residual = parseFamilyKey(type, k, *c.arm))
      c.ocp.constraints.push_back({type.name, std::move(residual)});
  k.finish();
}

// The closed loop evaluates the constraints at the plant's sites of the same names.
void checkPlantSites(const Config& c) {
  const mjModel *ocp = c.arm->mj(), *plant = c.plant_arm->mj();
  for (const ConstraintFamily& f : c.ocp.constraints)
    for (const SiteRequest& s : f.residual->sites()) {
      const std::string name = mj_id2name(ocp, mjOBJ_SITE, s.site);
      if (mj_name2id(plant, mjOBJ_SITE, name.c_str()) < 0)
        fail("plant.model", c.plant.model + " has no site named '" + name +
                                "', which constraints." + f.name + " reads");
    }
}

void parseInitialQ(Params& p, Config& c) {
  const int nv = c.arm->nv();
  if (!p.has("initial_q")) fail("initial_q", noModelDefault(c));
  c.initial_q = vector(p, "initial_q", Vec(), nv);
  const mjModel* m = c.arm->mj();
  for (int j = 0; j < m->njnt; ++j) {
    const double* range = m->jnt_range + 2 * j;
    const double q = c.initial_q[m->jnt_dofadr[j]];
    if (m->jnt_limited[j] && !(q >= range[0] && q <= range[1]))
      fail("initial_q[" + std::to_string(m->jnt_dofadr[j]) + "]",
           "outside the joint's range [" + show(range[0]) + ", " + show(range[1]) + "] (got " +
               show(q) + ")");
  }
  // Regularise towards the configuration the arm starts in, as the paper does.
  c.ocp.x_ref = Vec::Zero(2 * nv);
  c.ocp.x_ref.head(nv) = c.initial_q;
}

void parseTask(Params& p, const std::string& base_dir, Config& c) {
  Params t = p.object("task");
  TaskConfig& task = c.task;
  task.type = t.string("type", task.type);
  try {
    task.motion = makeTask(task.type, t, base_dir);
  } catch (const std::invalid_argument& e) {
    // The type's own keys name themselves; an unknown type is the key's.
    const std::string what = e.what();
    if (what.rfind("unknown task type", 0) == 0) fail(t.keyPath("type"), what);
    throw;
  }
  task.start_s = t.number("start_s", task.start_s, 0, kInf);
  task.score_from_s =
      t.number("score_from_s", task.start_s < c.duration_s ? task.start_s : 0.0, 0, kInf);
  task.score_to_s = t.number("score_to_s", c.duration_s, 0, kInf);
  task.schedule = oneOf(t, "schedule", toString(task.schedule), kSchedules, "schedule") ==
                          std::string("authors")
                      ? Schedule::Authors
                      : Schedule::PerNode;
  if (!(task.score_from_s < c.duration_s))
    fail(t.keyPath("score_from_s"),
         "must be < duration_s = " + show(c.duration_s) + " (got " + show(task.score_from_s) + ")");
  if (!(task.score_to_s > task.score_from_s))
    fail(t.keyPath("score_to_s"), "must be > task.score_from_s = " + show(task.score_from_s) +
                                      " (got " + show(task.score_to_s) + ")");
  // One control cycle per plant step, scored as the metrics score them.
  const double cycle_s = c.arm->mj()->opt.timestep;
  const long cycles = cycleCount(c.duration_s, cycle_s);
  if (cycles < 1)
    fail("duration_s", "shorter than one control cycle, the model's timestep " + show(cycle_s) +
                           " s (got " + show(c.duration_s) + ")");
  const size_t n = static_cast<size_t>(cycles);
  if (std::min(cycleAt(task.score_to_s, cycle_s), n) <=
      std::min(cycleAt(task.score_from_s, cycle_s), n))
    fail(t.keyPath("score_to_s"), "the scored window from " + show(task.score_from_s) +
                                      " s holds no control cycle of " + show(cycle_s) + " s");
  t.finish();
}

void parseDisturbance(Params& p, Config& c) {
  Params d = p.object("disturbance");
  DisturbanceConfig& dist = c.disturbance;
  // Without a default of the model's, the pushes act where the tracked site is.
  const mjModel* ocp_model = c.arm->mj();
  const char* site_body =
      mj_id2name(ocp_model, mjOBJ_BODY, ocp_model->site_bodyid[c.arm->eeSite()]);
  dist.body = d.string("body", site_body ? site_body : "");
  // The plant is what is pushed.
  const int body = mj_name2id(c.plant_arm->mj(), mjOBJ_BODY, dist.body.c_str());
  if (body < 0)
    fail(d.keyPath("body"), "no body named '" + dist.body + "' in " + c.plant.model);
  if (body == 0)
    fail(d.keyPath("body"), "'" + dist.body + "' is the world body: it cannot be pushed");
  const nlohmann::json& pushes = d.raw("pushes");
  if (pushes.is_null()) {
    dist.pushes = c.scenario == "disturbance" ? defaultPushes() : std::vector<Push>{};
  } else {
    if (!pushes.is_array())
      fail(d.keyPath("pushes"), "must be an array of pushes (got " + pushes.dump() + ")");
    dist.pushes.clear();
    for (size_t i = 0; i < pushes.size(); ++i) {
      Params e(pushes[i], d.keyPath("pushes") + "[" + std::to_string(i) + "]");
      Push push;
      push.start_s = e.number("start_s", push.start_s, 0, kInf);
      push.duration_s = positive(e, "duration_s", push.duration_s, kInf);
      push.force_n = vector(e, "force_n", push.force_n, 3);
      e.finish();
      dist.pushes.push_back(push);
    }
  }
  // The defaults too: they must fit a shortened run.
  for (size_t i = 0; i < dist.pushes.size(); ++i) {
    const Push& push = dist.pushes[i];
    if (push.start_s + push.duration_s > c.duration_s)
      fail(d.keyPath("pushes") + "[" + std::to_string(i) + "]",
           "push from " + show(push.start_s) + " s to " + show(push.start_s + push.duration_s) +
               " s is outside the run (duration_s = " + show(c.duration_s) + ")");
  }
  if (c.scenario == "circle" && !dist.pushes.empty())
    fail(d.keyPath("pushes"), "scenario 'circle' has no pushes (use scenario 'disturbance')");
  d.finish();
}

void parseSolver(Params& p, Config& c) {
  Params s = p.object("solver");
  SolverConfig& sc = c.solver;
  sc.name = keys::oneOf(s, "name", sc.name, solverTypes()).name;
  const nlohmann::json& params = s.raw("params");
  if (!params.is_null() && !params.is_object())
    fail(s.keyPath("params"), "must be an object (got " + params.dump() + ")");
  // The solver checks its own keys, and its parameters() fill in the defaults.
  sc.params =
      makeSolver(sc.name, params.is_null() ? nlohmann::json::object() : params)->parameters();

  Params b = s.object("budget");
  BudgetConfig& budget = sc.budget;
  const std::string mode = oneOf(b, "mode", toString(budget.mode), kBudgetModes, "budget mode");
  budget.mode = mode == "iterations"   ? BudgetMode::Iterations
                : mode == "wall_clock" ? BudgetMode::WallClock
                                       : BudgetMode::EqualCompute;
  budget.iterations = b.integer("iterations", budget.iterations, 1, 1000000);
  budget.wall_us = positive(b, "wall_us", budget.wall_us, 1e7);
  budget.tolerance = b.number("tolerance", budget.tolerance, 0, kInf);
  b.finish();

  sc.feedback = s.boolean("feedback", sc.feedback);
  sc.warmup_iterations = s.integer("warmup_iterations", sc.warmup_iterations, 0, 10000000);
  sc.warmup_tolerance = s.number("warmup_tolerance", sc.warmup_tolerance, 0, kInf);
  s.finish();
}

}  // namespace

const Registry<ScenarioType>& scenarios() {
  static const Registry<ScenarioType> table(
      "scenario", {
                      {"circle", "the paper's circle: a config with pushes is rejected"},
                      {"disturbance", "the circle with defaultPushes() unless disturbance.pushes"},
                      {"circle-wall", "nothing: its config holds the wall"},
                      {"circle-joint-limit", "nothing: its config holds the joint limit"},
                  });
  return table;
}

nlohmann::json runIdentity(const Config& c) {
  const BudgetConfig& b = c.solver.budget;
  std::string budget = std::to_string(b.iterations) + " it";
  if (b.mode == BudgetMode::WallClock) budget = show(b.wall_us) + " us";
  if (b.mode == BudgetMode::EqualCompute) budget = show(b.wall_us) + " us equal compute";
  const bool constrained =
      c.ocp.control_bounds.enabled() || !ConstraintSet(c.ocp.constraints, c.arm->nv()).empty();
  return {{"model", std::filesystem::path(c.model).stem().string()},
          {"task", c.task.type},
          {"solver", c.solver.name},
          {"budget", budget},
          {"pushes", c.disturbance.pushes.size()},
          {"constrained", constrained},
          {"label", c.label}};
}

std::string runLabel(const Config& c) {
  const nlohmann::json id = runIdentity(c);
  std::string line;
  for (const char* key : {"model", "task", "solver", "budget"})
    line += (line.empty() ? "" : " ") + id[key].get<std::string>();
  if (const size_t pushes = id["pushes"]; pushes > 0)
    line += ", " + std::to_string(pushes) + (pushes == 1 ? " push" : " pushes");
  if (id["constrained"].get<bool>()) line += ", constrained";
  if (!c.label.empty()) line += " [" + c.label + "]";
  return line;
}

const char* toString(BudgetMode mode) { return kBudgetModes[static_cast<int>(mode)]; }
const char* toString(Schedule schedule) { return kSchedules[static_cast<int>(schedule)]; }

long cycleCount(double duration_s, double timestep_s) {
  return std::lround(duration_s / timestep_s);
}

size_t cycleAt(double t_s, double timestep_s) {
  return static_cast<size_t>(std::max(0.0, std::ceil(t_s / timestep_s - 1e-9)));
}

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
    c.label = p.string("label", c.label);
    c.scenario = keys::oneOf(p, "scenario", c.scenario, scenarios()).name;
    c.duration_s = positive(p, "duration_s", c.duration_s, 3600);
    parseModel(p, base_dir, c);
    parseInitialQ(p, c);
    parseOcp(p, c);
    parseConstraints(p, c);
    checkPlantSites(c);
    parseTask(p, base_dir, c);
    parseDisturbance(p, c);
    parseSolver(p, c);
    p.finish();
    return c;
  } catch (const std::invalid_argument& e) {
    // Params and the solvers throw std::invalid_argument with the key path first.
    throw InputError(e.what());
  }
}

namespace {
nlohmann::json torqueBoundsJson(const ControlBounds& b) {
  if (!b.enabled()) return {{"enabled", false}};
  nlohmann::json limits = nlohmann::json::array();
  for (int i = 0; i < b.lower.size(); ++i) limits.push_back({b.lower[i], b.upper[i]});
  return {{"enabled", true}, {"limits_nm", limits}};
}

nlohmann::json constraintsJson(const Config& c) {
  nlohmann::json j = toJson(c.ocp.constraints);
  j["torque"] = torqueBoundsJson(c.ocp.control_bounds);
  return j;
}

// The resolved config but for ocp.ee_orientation_ref, which toJson adds when set.
// The term list as the config spelled it: the paper's weights, or the list.
nlohmann::json costsJson(const Config& c) {
  if (const auto& w = c.paper_weights)
    return {{"weights",
             {{"ee_tracking", w->ee_tracking},
              {"ee_tracking_terminal", w->ee_tracking_terminal},
              {"ee_reaching", w->ee_reaching},
              {"ee_reaching_terminal", w->ee_reaching_terminal.value()},
              {"state_reg", w->state_reg},
              {"state_reg_terminal", w->state_reg_terminal.value()},
              {"torque_reg", w->torque_reg},
              {"state_w", toJson(w->state_w)},
              {"torque_w", toJson(w->torque_w)},
              {"ee_orientation", w->ee_orientation}}}};
  nlohmann::json list = nlohmann::json::array();
  for (const Cost& term : c.ocp.costs) list.push_back(toJson(term));
  return {{"costs", list}};
}

nlohmann::json keysWithValues(const Config& c) {
  nlohmann::json pushes = nlohmann::json::array();
  for (const Push& p : c.disturbance.pushes)
    pushes.push_back(
        {{"start_s", p.start_s}, {"duration_s", p.duration_s}, {"force_n", toJson(p.force_n)}});
  const BudgetConfig& b = c.solver.budget;
  nlohmann::json j = {{"label", c.label},
          {"scenario", c.scenario},
          {"duration_s", c.duration_s},
          {"model", c.model},
          {"ee_site", c.ee_site},
          {"provider", c.provider},
          {"ocp", {{"horizon", c.ocp.horizon}, {"dt_s", c.ocp.dt_s}}},
          {"constraints", constraintsJson(c)},
          {"initial_q", toJson(c.initial_q)},
          {"task",
           {{"type", c.task.type},
            {"start_s", c.task.start_s},
            {"score_from_s", c.task.score_from_s},
            {"score_to_s", c.task.score_to_s},
            {"schedule", toString(c.task.schedule)}}},
          {"disturbance", {{"body", c.disturbance.body}, {"pushes", pushes}}},
          {"solver",
           {{"name", c.solver.name},
            {"params", c.solver.params},
            {"budget",
             {{"mode", toString(b.mode)},
              {"iterations", b.iterations},
              {"wall_us", b.wall_us},
              {"tolerance", b.tolerance}}},
            {"feedback", c.solver.feedback},
            {"warmup_iterations", c.solver.warmup_iterations},
            {"warmup_tolerance", c.solver.warmup_tolerance}}},
          {"plant",
           {{"model", c.plant.model},
            {"payload_kg", c.plant.payload_kg},
            {"payload_offset_m", toJson(c.plant.payload_offset_m)},
            {"frictionloss", toJson(c.plant.frictionloss)},
            {"damping", toJson(c.plant.damping)},
            {"armature", toJson(c.plant.armature)},
            {"ocp_mass_scale", c.plant.ocp_mass_scale},
            {"measurement_delay_cycles", c.plant.measurement_delay_cycles},
            {"q_noise_std", c.plant.q_noise_std},
            {"v_noise_std", c.plant.v_noise_std},
            {"torque_delay_cycles", c.plant.torque_delay_cycles},
            {"torque_noise_std", c.plant.torque_noise_std},
            {"seed", c.plant.seed},
            {"timestep_s", c.plant.timestep_s}}}};
  j["task"].update(c.task.motion->keys());
  j["ocp"].update(costsJson(c));
  return j;
}
}  // namespace

nlohmann::json toJson(const Config& c) {
  nlohmann::json json = keysWithValues(c);
  // Only when set: unset it is the site's orientation at x_ref, and a config
  // may not spell a default as null.
  if (c.paper_weights)
    if (const auto& q = c.paper_weights->ee_orientation_ref)
      json["ocp"]["ee_orientation_ref"] = {q->w(), q->x(), q->y(), q->z()};
  return json;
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
