#include "solvers/agd_al.h"

#include <gtest/gtest.h>

#include "harness/app/config.h"
#include "solvers/registry.h"
#include "tests/constraint_support.h"
#include "tests/harness_support.h"
#include "tests/support.h"

namespace mpc {
namespace {

std::string parameterError(const nlohmann::json& params) {
  try {
    makeSolver("agd-al", params);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(AgdAl, ParametersAreCheckedAndAgdsPassThrough) {
  EXPECT_EQ(parameterError({{"penalty_grwth", 2}}), "solver.params.penalty_grwth: unknown key");
  EXPECT_EQ(parameterError({{"penalty_initial", 10}, {"penalty_max", 1}}),
            "solver.params.penalty_max: must be >= penalty_initial");
  EXPECT_EQ(parameterError({{"multiplier_update_every", 0}})
                .rfind("solver.params.multiplier_update_every", 0),
            0u);
  const nlohmann::json p =
      makeSolver("agd-al", {{"alpha", 0.05}, {"penalty_growth", 3}})->parameters();
  EXPECT_EQ(p["alpha"], 0.05);
  EXPECT_EQ(p["penalty_growth"], 3.0);
  EXPECT_EQ(p["reset_multipliers"], false);
}

// Without constraints the augmented Lagrangian is J: agd-al is agd, iterate
// for iterate.
TEST(AgdAl, IsAgdWithoutConstraints) {
  Ocp ocp = test::paperOcp();
  Trajectory a = test::gravityGuess(ocp), b = a;
  makeSolver("agd")->solve(ocp, a, Budget{20});
  makeSolver("agd-al")->solve(ocp, b, Budget{20});
  for (int k = 0; k < ocp.horizon(); ++k) EXPECT_EQ(a.us[k], b.us[k]) << "node " << k;
}

class AgdAlOpenLoop : public testing::TestWithParam<test::ConstrainedProblem> {};

// The scenario's open-loop problem: Ipopt's converged constrained optimum is
// the reference, and the constraint binds there (the unconstrained optimum
// violates it). ADAM's constant step keeps its iterate oscillating (the cost
// by a few %), so agd-al runs a step schedule: 8000 iterations at agd's
// alpha = 0.1, then 2000 at 0.02 and 2000 at 0.005 (parameters changed
// between solves carry the moments and multipliers on), with penalty_max =
// 100 (at the default 1e6 the penalty grows to its cap on these
// oscillations and the wall's problem ends 6 % above the optimum, measured).
// A quarter of this schedule (3000 iterations) reaches the wall's optimum
// within 1 % but leaves the joint limit's 1.9 % above it, feasible: at mu =
// 100 on a row in rad ADAM needs the longer schedule (0.15 %, measured).
TEST_P(AgdAlOpenLoop, ReachesIpoptsConstrainedOptimum) {
  const Config c = loadConfig(GetParam().config, GetParam().overrides);
  OpenLoopProblem p = test::openLoopAssembled(c);
  Trajectory ipopt = p.guess;
  ASSERT_EQ(makeSolver("ipopt")->solve(p.ocp, ipopt, Budget{300, 0, 1e-9}).status,
            SolveStatus::Converged);
  const auto data = p.ocp.createData();
  const double optimum = p.ocp.rollout(*data, ipopt.us, ipopt.xs);
  EXPECT_LE(test::maxViolation(p.ocp, ipopt.us), 1e-6);

  Config free = c;
  free.ocp.constraints.clear();
  OpenLoopProblem unconstrained = test::openLoopAssembled(free);
  Trajectory u = unconstrained.guess;
  makeSolver("ipopt")->solve(unconstrained.ocp, u, Budget{300, 0, 1e-9});
  EXPECT_GT(test::maxViolation(p.ocp, u.us), 1e-2) << "the constraint does not bind";

  Trajectory t = p.guess;
  auto solver = makeSolver("agd-al", {{"penalty_max", 100}});
  EXPECT_EQ(solver->solve(p.ocp, t, Budget{8000}).iterations, 8000);
  solver->setParameters({{"penalty_max", 100}, {"alpha", 0.02}});
  EXPECT_EQ(solver->solve(p.ocp, t, Budget{2000}).iterations, 2000);
  solver->setParameters({{"penalty_max", 100}, {"alpha", 0.005}});
  EXPECT_EQ(solver->solve(p.ocp, t, Budget{2000}).iterations, 2000);
  const double cost = p.ocp.rollout(*data, t.us, t.xs);
  const double violation = test::maxViolation(p.ocp, t.us);
  EXPECT_NEAR(cost, optimum, 0.01 * std::abs(optimum));
  EXPECT_LE(violation, 1e-3);
  std::cout << GetParam().name << ": Ipopt J* = " << optimum << ", agd-al J = " << cost << " (gap "
            << (cost - optimum) / std::abs(optimum) << "), violation " << violation
            << " after 12000 iterations\n";
}

INSTANTIATE_TEST_SUITE_P(Scenarios, AgdAlOpenLoop, testing::ValuesIn(test::constrainedProblems()),
                         [](const auto& info) { return std::string(info.param.name); });

// The multipliers carried from cycle to cycle hold the push-back the
// constraint needs; reset every cycle they restart from zero and the 8
// iterations of a cycle rebuild only part of it. A short closed-loop run.
nlohmann::json closedLoopViolation(const std::string& config, const char* family, bool reset) {
  const Config c = loadConfig(
      config, {"duration_s=4", "solver.name=agd-al",
               "solver.params.reset_multipliers=" + std::string(reset ? "true" : "false")});
  const RunResult run = test::runAssembled(c);
  EXPECT_EQ(run.metrics["status"], "ok");
  return run.metrics["constraints"][family];
}

TEST(AgdAl, CarriedMultipliersViolateLessThanResetOnesInClosedLoop) {
  const nlohmann::json carried = closedLoopViolation(test::kWall, "ee_half_spaces", false);
  const nlohmann::json reset = closedLoopViolation(test::kWall, "ee_half_spaces", true);
  std::cout << "wall, 4 s: carried " << carried.dump() << "\nreset " << reset.dump() << "\n";
  EXPECT_LT(carried["violation_integral"].get<double>(), reset["violation_integral"].get<double>());
  EXPECT_LT(carried["max_violation"].get<double>(), reset["max_violation"].get<double>());
}

}  // namespace
}  // namespace mpc
