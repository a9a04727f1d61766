// The cost-term registry (problems/costs/terms.h) and the config's term list
// (ocp.costs): every registered type's derivatives against finite
// differences, the list's errors, and the paper's shorthand equal to its list.
#include <gtest/gtest.h>

#include <fstream>

#include "harness/loop/closed_loop.h"
#include "harness/app/output.h"
#include "harness_support.h"
#include "problems/costs/terms.h"
#include "support.h"

namespace mpc {
namespace {

// The residual's dense Jacobians against central differences of calc, and
// its products against the dense Jacobians, at random states and torques.
// Run over the registry, so that a new term type is checked by being listed.
void expectDerivativesMatch(const TermType& type, const std::string& model) {
  const auto arm =
      ArmModel::load(std::string(MPC_SOURCE_DIR) + "/problems/models/" + model + ".xml");
  const auto provider = makeDynamicsProvider("analytic", arm);
  const int nv = arm->nv(), nx = 2 * nv;
  std::mt19937 rng(31);
  const Vec x_ref = test::randomState(rng, *arm), state_w = Vec::Constant(nx, 1.5), none;
  Params keys(nlohmann::json::object(), "entry");
  const auto residual = type.make(keys, {*provider, x_ref, 0.04, state_w, none});
  const std::string what = std::string(type.name) + " on " + model;
  auto dyn = provider->createData(), moved = provider->createData();
  test::ResidualOnNode on(*residual, *dyn), moved_on(*residual, *moved);
  ResidualData *data = on.data.get(), *moved_data = moved_on.data.get();
  const int m = residual->size();
  const double h = 1e-6, c = 0.7;
  for (int trial = 0; trial < 5; ++trial) {
    const Vec x = test::randomState(rng, *arm);
    const Vec u = test::randomTorque(rng, *arm);
    provider->calcDiff(*dyn, x, u, 0.04);
    const VecRef xr = x, ur = u;
    const NodePoint p{xr, ur, *dyn};
    residual->calc(*data, p);
    Mat rx(m, nx), ru(m, nv);
    residual->jacobians(*data, p, rx, ru);

    // Central differences in (x, u) together: column j of [rx ru].
    Mat fd(m, nx + nv);
    for (int j = 0; j < nx + nv; ++j) {
      Vec r[2];
      for (int side = 0; side < 2; ++side) {
        Vec xs = x, us = u;
        (j < nx ? xs[j] : us[j - nx]) += side ? -h : h;
        provider->calc(*moved, xs, us, 0.04);
        const VecRef xsr = xs, usr = us;
        residual->calc(*moved_data, {xsr, usr, *moved});
        r[side] = moved_data->r;
      }
      fd.col(j) = (r[0] - r[1]) / (2 * h);
    }
    Mat dense(m, nx + nv);
    dense << rx, ru;
    EXPECT_LT((dense - fd).norm(), 1e-6 * (1 + fd.norm())) << what << ", trial " << trial;

    // addVjp's gradient, its gravity channel lg resolved as the OCP does
    // (lu += lg, lx_q -= dg/dq^T lg), is c R^T g.
    const Vec g = Vec::NullaryExpr(m, [&] { return std::uniform_real_distribution<>(-1, 1)(rng); });
    CostDerivatives out(nx, nv);
    residual->addVjp(*data, p, c, g, out);
    Vec lx = out.lx, lu = out.lu + out.lg;
    lx.head(nv) -= dyn->gravity_dq.transpose() * out.lg;
    EXPECT_LT((lx - c * rx.transpose() * g).norm(), 1e-12 * (1 + lx.norm())) << what;
    EXPECT_LT((lu - c * ru.transpose() * g).norm(), 1e-12 * (1 + lu.norm())) << what;
    // The Gauss-Newton blocks are c R^T R.
    residual->addGaussNewton(*data, p, c, out);
    auto close = [&](const Mat& a, const Mat& b) {
      return (a - b).norm() <= 1e-12 * (1 + b.norm());
    };
    EXPECT_TRUE(close(out.lxx, c * rx.transpose() * rx)) << what << ": lxx";
    EXPECT_TRUE(close(out.luu, c * ru.transpose() * ru)) << what << ": luu";
    EXPECT_TRUE(close(out.lux, c * ru.transpose() * rx)) << what << ": lux";
  }
}

TEST(Terms, EveryRegisteredTypesDerivativesMatchFiniteDifferences) {
  for (const TermType& type : termTypes().entries())
    for (const char* model : {"iiwa14", "ur5e"}) expectDerivativesMatch(type, model);
}

TEST(Terms, TheRegistryHasEachNameOnceAndTheJointVelocityTerm) {
  const std::vector<std::string> names = termTypes().names();
  for (size_t i = 0; i < names.size(); ++i)
    for (size_t j = 0; j < i; ++j) EXPECT_NE(names[i], names[j]);
  EXPECT_NE(termTypes().find("joint_velocity"), nullptr);
  EXPECT_EQ(termTypes().find("joint_velocit"), nullptr);
  EXPECT_THROW(termTypes().at("joint_velocit"), std::invalid_argument);
}

// The circle's document with its terms given as a list (ocp.weights keeps
// only the model's scales, as a model's defaults file gives them).
nlohmann::json circleWithList(const nlohmann::json& costs) {
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(test::kCircle));
  nlohmann::json& weights = doc["ocp"]["weights"];
  weights = {{"state_w", weights["state_w"]}, {"torque_w", weights["torque_w"]}};
  doc["ocp"]["costs"] = costs;
  doc["duration_s"] = 2.5;
  return doc;
}

Config parse(const nlohmann::json& doc) {
  return parseConfig(doc, std::string(MPC_SOURCE_DIR) + "/configs");
}

std::string error(const nlohmann::json& doc) {
  try {
    parse(doc);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// The shorthand and its list, spelled out, are the same OCP: the closed loop
// through the circle's start gives the same records bit for bit.
TEST(Terms, ThePapersWeightsAndTheirListRunTheSameClosedLoop) {
  const Config paper = test::shortCircle(2.5);
  nlohmann::json list = nlohmann::json::array();
  for (const Cost& term : paper.ocp.costs) list.push_back(toJson(term));
  const Config listed = parse(circleWithList(list));
  ASSERT_FALSE(listed.paper_weights);
  ASSERT_EQ(listed.ocp.costs.size(), 3u);
  const RunResult a = test::runAssembled(paper), b = test::runAssembled(listed);
  ASSERT_EQ(a.cycles.size(), b.cycles.size());
  for (size_t i = 0; i < a.cycles.size(); ++i) {
    ASSERT_EQ(a.cycles[i].ee_m, b.cycles[i].ee_m) << "cycle " << i;
    ASSERT_EQ(a.cycles[i].cost.value, b.cycles[i].cost.value) << "cycle " << i;
  }
  EXPECT_EQ(a.metrics["running_cost"], b.metrics["running_cost"]);
  // The list's resolved config parses back to itself.
  const nlohmann::json resolved = toJson(listed);
  EXPECT_EQ(toJson(parseConfig(resolved, "/elsewhere")), resolved);
  EXPECT_TRUE(resolved["ocp"].contains("costs"));
  EXPECT_FALSE(resolved["ocp"].contains("weights"));
}

// A term added by the list alone: its value is in the metrics and the CSV
// under its name, and the run stays finite.
TEST(Terms, AJointVelocityTermIsScoredUnderItsName) {
  const Config c = parse(circleWithList(
      {{{"type", "state_reg"}, {"weight", 0.01}, {"terminal_weight", 0.0004}},
       {{"type", "ee_position"}, {"weight", 30}},
       {{"type", "torque_reg"}, {"weight", 1e-4}},
       {{"type", "joint_velocity"}, {"name", "damping"}, {"weight", 0.05}}}));
  const RunResult run = test::runAssembled(c);
  ASSERT_TRUE(run.metrics["running_cost"].contains("damping")) << run.metrics["running_cost"];
  const double damping = run.metrics["running_cost"]["damping"];
  EXPECT_GT(damping, 0);
  EXPECT_LT(damping, run.metrics["running_cost"]["mean"].get<double>());
  const std::string csv = timeSeriesCsv(run.cycles, c.ocp.costs, run.torques_nm,
                                        run.positions_rad, static_cast<int>(c.initial_q.size()));
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find("running_cost,damping_cost,ee_tracking_cost,state_reg_cost,"
                        "torque_reg_cost,solve_time_us"),
            std::string::npos)
      << header;
}

// A term's site is one of the model's, by name (the circle's model has one,
// "ee"); the metrics echo it only when given.
TEST(Terms, AnUnknownSiteIsAnErrorNamingTheKeyAndTheModelsSites) {
  const std::string model = std::string(MPC_SOURCE_DIR) + "/problems/models/iiwa14_authors.xml";
  const nlohmann::json state = {{"type", "state_reg"}};
  EXPECT_EQ(error(circleWithList({state, {{"type", "ee_position"}, {"site", "foo"}}})),
            "ocp.costs[1].site: no site named 'foo' in model " + model + " (sites: ee)");
  EXPECT_EQ(error(circleWithList({state, {{"type", "ee_orientation"}, {"site", "elbow"}}})),
            "ocp.costs[1].site: no site named 'elbow' in model " + model + " (sites: ee)");
  const Config c = parse(circleWithList(
      {state, {{"type", "ee_position"}, {"site", "ee"}}, {{"type", "ee_orientation"}}}));
  EXPECT_EQ(toJson(c.ocp.costs[1]).value("site", ""), "ee");
  EXPECT_FALSE(toJson(c.ocp.costs[2]).contains("site"));
}

TEST(Terms, BadListsNameTheEntryAndTheKey) {
  const nlohmann::json state = {{"type", "state_reg"}};
  EXPECT_EQ(error(circleWithList({{{"type", "spring"}}})),
            "ocp.costs[0].type: unknown cost term type 'spring' (valid: " +
                termTypes().joinedNames() + ")");
  EXPECT_NE(error(circleWithList({state, {{"weight", 1}}})).find("ocp.costs[1].type: missing"),
            std::string::npos);
  EXPECT_EQ(
      error(circleWithList({state, state})),
      "ocp.costs[1].name: 'state_reg' is the name of ocp.costs[0] too (names must be unique)");
  EXPECT_EQ(error(circleWithList({{{"type", "torque_reg"}, {"terminal_weight", 1}}})),
            "ocp.costs[0].terminal_weight: must be 0 (the term needs u: it has no terminal part)");
  EXPECT_EQ(error(circleWithList({{{"type", "state_reg"}, {"state_W", 1}}})),
            "ocp.costs[0].state_W: unknown key");
  EXPECT_EQ(error(circleWithList({{{"type", "joint_velocity"}, {"weight", -1}}})),
            "ocp.costs[0].weight: must be in [0, inf] (got -1)");
  EXPECT_EQ(error(circleWithList({{{"type", "joint_velocity"},
                                   {"velocity_w", {1, 1, 1, -1, 1, 1, 1}}}})),
            "ocp.costs[0].velocity_w[3]: must be >= 0 (got -1)");
  EXPECT_NE(error(circleWithList({{{"type", "state_reg"}, {"name", "mean"}}}))
                .find("ocp.costs[0].name: 'mean' must be"),
            std::string::npos);
  EXPECT_NE(error(circleWithList(1)).find("ocp.costs: must be an array of terms"),
            std::string::npos);
  // The shorthand's keys beside the list: each weight is its entry's.
  nlohmann::json both = circleWithList({state});
  both["ocp"]["weights"]["ee_tracking"] = 30;
  EXPECT_NE(error(both).find("ocp.weights.ee_tracking: with ocp.costs, each term's weight is "
                             "its entry's"),
            std::string::npos)
      << error(both);
  nlohmann::json ref = circleWithList({state});
  ref["ocp"]["ee_orientation_ref"] = {1, 0, 0, 0};
  EXPECT_NE(error(ref).find("ocp.ee_orientation_ref: with ocp.costs"), std::string::npos);
}

}  // namespace
}  // namespace mpc
