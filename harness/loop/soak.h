// mpcbench soak: one long closed loop under seeded random pushes, sampled as
// it runs (make soak: configs/disturbance.json for 600 s, agd and ddp).
//
// The config's run with its pushes replaced by random ones drawn from the
// seed: one every 1.5 to 4.5 s from the task's start, each 0.05 to 0.5 s
// long, 5 to 40 N in a direction uniform on the sphere (configs/
// disturbance.json's are 20 to 40 N for 1 s). No record is kept (runLoop),
// so memory does not grow with the cycles by design. Every sample_s seconds
// of simulated time a sample holds the process's resident memory
// (/proc/self/statm), the window's solve time p50, p99 and max (nearest
// rank, as the metrics file's), its largest tracking error and deadline
// misses, and the wall time since the loop started; a last window shorter
// than sample_s is dropped. plots/soak_slopes.py fits the slopes. Sampling
// allocates nothing per cycle: the window's buffer and the samples are
// reserved before the loop.
#pragma once

#include <nlohmann/json.hpp>

#include "harness/loop/assembly.h"
#include "harness/loop/settings.h"

namespace mpc {

struct SoakOptions {
  unsigned seed = 1;     // the pushes' times, lengths, directions and magnitudes
  double sample_s = 10;  // simulated seconds per sample
};

// The random pushes as the config's disturbance.pushes (JSON), drawn from
// the seed inside [first_s, duration_s).
nlohmann::json randomPushes(unsigned seed, double first_s, double duration_s);

// The soak's result (kind "soak", not yet stamped): config's run, with its
// pushes already replaced by randomPushes, sampled. Throws InputError when
// sample_s is outside (0, duration_s], before the run.
nlohmann::json runSoak(const Config& config, const Assembly& assembly, const SoakOptions& options);

}  // namespace mpc
