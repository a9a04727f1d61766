// The OCP as one model and a data per solver (problems/ocp.h, ocp_data.h):
// solvers sharing a model do not see each other, a data follows the
// model's changes, and a data of another model is refused.
#include <gtest/gtest.h>

#include "solvers/registry.h"
#include "support.h"

namespace mpc {
namespace {

// Two solvers alternating on one model give what each gives on a model of its own.
TEST(OcpData, SolversSharingAModelGiveWhatEachGivesAlone) {
  const Ocp shared = test::paperOcp();
  const Ocp agd_own = test::paperOcp(), ddp_own = test::paperOcp();
  auto agd = makeSolver("agd"), ddp = makeSolver("ddp");
  auto agd_alone = makeSolver("agd"), ddp_alone = makeSolver("ddp");
  Trajectory a = test::gravityGuess(shared), d = a, a_alone = a, d_alone = a;
  for (int solve = 0; solve < 3; ++solve) {
    agd->solve(shared, a, Budget{4});
    ddp->solve(shared, d, Budget{1});
    agd_alone->solve(agd_own, a_alone, Budget{4});
    ddp_alone->solve(ddp_own, d_alone, Budget{1});
  }
  for (int k = 0; k < shared.horizon(); ++k) {
    EXPECT_EQ(a.us[k], a_alone.us[k]) << "agd, node " << k;
    EXPECT_EQ(d.us[k], d_alone.us[k]) << "ddp, node " << k;
    EXPECT_EQ(ddp->feedbackGains()[k], ddp_alone->feedbackGains()[k]) << "node " << k;
  }
}

// A data made before a change of the model's targets or x0 evaluates the
// changed problem, as a new data does.
TEST(OcpData, ADataFollowsTheModelsChanges) {
  Ocp ocp = test::paperOcp();
  const auto before = ocp.createData();
  Trajectory t = test::gravityGuess(ocp);
  const double first = ocp.rollout(*before, t.us, t.xs);
  test::setTarget(ocp, 3, test::target(ocp, 3) + Eigen::Vector3d(0, 0.05, 0));
  Vec x0 = ocp.initialState();
  x0[1] += 0.01;
  ocp.setInitialState(x0);
  const auto after = ocp.createData();
  std::vector<Vec> xs = t.xs;
  const double changed = ocp.rollout(*before, t.us, t.xs);
  EXPECT_NE(changed, first);
  EXPECT_EQ(changed, ocp.rollout(*after, t.us, xs));
  EXPECT_EQ(t.xs, xs);
}

TEST(OcpData, ADataOfAnotherModelIsALogicError) {
  const Ocp ocp = test::paperOcp(), other = test::paperOcp();
  const auto data = other.createData();
  Trajectory t = test::gravityGuess(ocp);
  EXPECT_THROW(ocp.rollout(*data, t.us, t.xs), std::logic_error);
  // A solver's data slot gets one of the OCP it is asked for.
  std::unique_ptr<OcpData> slot = other.createData();
  const OcpData* was = slot.get();
  EXPECT_NE(&ocp.data(slot), was);
  EXPECT_NO_THROW(ocp.rollout(*slot, t.us, t.xs));
  EXPECT_EQ(&ocp.data(slot), slot.get());
}

}  // namespace
}  // namespace mpc
