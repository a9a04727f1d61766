// The closed loop: a MuJoCo plant stepping at its timestep, and the MPC
// solving once per step from the measured state under the configured budget.
// configs/README.md describes the cycle, the deadline rule and every metric.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/loop/assembly.h"
#include "harness/loop/metrics.h"
#include "harness/loop/settings.h"

namespace mpc {

struct RunOptions {
  bool progress = false;  // report progress on stderr
  // Called with each cycle's record at the end of the cycle (the plant
  // stepped), when set: what the soak samples and the allocation test counts
  // between. It must not allocate for a run to allocate nothing per cycle.
  std::function<void(const CycleRecord&)> on_cycle;
};

struct RunResult {
  nlohmann::json metrics;           // what the metrics file holds, but for the config's echo
  std::vector<CycleRecord> cycles;  // what the time-series CSV holds
  // The torque applied to the plant in each cycle (the clamped command after
  // the plant's delay and noise), nv per cycle: the CSV's torque columns.
  // Apart from the records, so that a cycle allocates nothing.
  std::vector<double> torques_nm;
  // The plant's joint positions at each cycle's start (where ee_m is measured),
  // nv per cycle: the CSV's q columns, which `mpcbench render` replays.
  std::vector<double> positions_rad;
};

// A diverging solver or plant ends the run early with status "diverged"; it
// is a result, not an error. Throws std::runtime_error when an equal_compute
// calibration cannot fit its line.
RunResult runClosedLoop(const Config& config, const Assembly& assembly,
                        const RunOptions& options = {});

// The loop alone, for runs too long to keep: no record is kept (memory does
// not grow with the cycles), so no metrics, no reference run and no
// per-iteration fit; each record goes to options.on_cycle.
struct LoopOutcome {
  long cycles = 0;  // completed
  bool diverged = false;
  long diverged_at = -1;
  std::string cause;
  nlohmann::json budget, warmup, status_counts;  // as in the metrics file
};
LoopOutcome runLoop(const Config& config, const Assembly& assembly, const RunOptions& options);

}  // namespace mpc
