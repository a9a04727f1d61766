// Each model's closed loop on its default task (configs/iiwa.json,
// panda.json, ur5e.json: the model's defaults file decides the task), with
// AGD at the paper's 8 iterations per cycle and DDP at 2: short runs (1.5 s
// of the task after its 2 s start) that must not diverge and must follow the
// task far better than an arm that ignores it.
#include <gtest/gtest.h>

#include "harness/loop/closed_loop.h"
#include "harness_support.h"

namespace mpc {
namespace {

struct Case {
  std::string model, solver;
  int iterations;
};

// Names the case in ctest's listing (instead of its bytes).
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.model << " " << c.solver << " " << c.iterations;
}

class DefaultTask : public ::testing::TestWithParam<Case> {};

RunResult run(const std::string& model, const std::vector<std::string>& overrides) {
  std::vector<std::string> all = {"duration_s=3.5", "solver.warmup_iterations=2000"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  return test::runAssembled(
      loadConfig(std::string(MPC_SOURCE_DIR) + "/configs/" + model + ".json", all));
}

TEST_P(DefaultTask, ClosedLoopTracksItWithoutDiverging) {
  const Case& c = GetParam();
  const RunResult tracked =
      run(c.model, {"solver.name=" + c.solver,
                    "solver.budget.iterations=" + std::to_string(c.iterations)});
  ASSERT_EQ(tracked.metrics["status"], "ok") << tracked.metrics["divergence"];
  EXPECT_EQ(tracked.metrics["iterations_per_cycle"]["max"], c.iterations);
  // The same arm with the tracking weights 0: it holds q0 and the task passes by.
  const RunResult ignored =
      run(c.model, {"solver.name=" + c.solver,
                    "solver.budget.iterations=" + std::to_string(c.iterations),
                    "ocp.weights.ee_tracking=0", "ocp.weights.ee_tracking_terminal=0"});
  ASSERT_EQ(ignored.metrics["status"], "ok");
  const double rms = tracked.metrics["tracking_error_mm"]["rms"].get<double>();
  const double ignored_rms = ignored.metrics["tracking_error_mm"]["rms"].get<double>();
  EXPECT_LT(rms, 0.6 * ignored_rms) << c.model << " " << c.solver << ": " << rms << " mm against "
                                    << ignored_rms << " mm ignoring the task";
}

INSTANTIATE_TEST_SUITE_P(RobotsAndTasks, DefaultTask,
                         ::testing::Values(Case{"iiwa", "agd", 8}, Case{"iiwa", "ddp", 2},
                                           Case{"panda", "agd", 8}, Case{"panda", "ddp", 2},
                                           Case{"ur5e", "agd", 8}, Case{"ur5e", "ddp", 2}),
                         [](const auto& info) { return info.param.model + "_" + info.param.solver; });

}  // namespace
}  // namespace mpc
