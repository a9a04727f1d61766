// Typed reads of config keys beyond Params's scalars, shared by the config
// loader (harness/app/config.cpp), the task types (harness/loop/tasks/) and the cost
// terms (problems/costs/): errors name the key path, as every config error does.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <stdexcept>
#include <string>

#include "problems/dynamics.h"
#include "problems/params.h"
#include "problems/registry.h"

namespace mpc::keys {

// An absolute path: a relative one resolves against base_dir (a config
// file's directory; "" the working directory).
std::string resolvePath(const std::string& path, const std::string& base_dir);
// A number as the messages print it.
std::string show(double v);
// Throws std::invalid_argument "KEY.PATH: what".
[[noreturn]] void fail(const std::string& key_path, const std::string& what);
// A number in (0, max]: Params::number takes closed ranges; dt, durations and
// deadlines must be > 0.
double positive(Params& p, const std::string& key, double fallback, double max);
// Throws unless the key is there: a key with no default of its own, which the
// model's defaults file (configs/README.md, "Model defaults") did not give.
void require(Params& p, const std::string& key);
// An array of `size` numbers, or fallback when the key is absent.
Vec vector(Params& p, const std::string& key, const Vec& fallback, int size);
// The same with every entry >= 0 (per-entry weights); throws naming the key
// when it is absent and fallback is empty (no default for this model).
Vec nonNegativeVector(Params& p, const std::string& key, const Vec& fallback, int size);

// [w, x, y, z] of unit norm within 1e-6 (not normalised here), or nullopt
// when the key is absent: ocp.ee_orientation_ref and the ee_orientation
// term's reference. (A trajectory file's quaternions, printed to fewer
// digits, are unit within 1e-3: harness/loop/tasks/trajectory.cpp.)
std::optional<Eigen::Quaterniond> unitQuaternion(Params& p, const std::string& key);

// A site of the arm's model, as a config entry names it: its id, and its
// name as given, "" when the key was absent.
struct Site {
  int id;
  std::string given;
};
// The site named at key, or the config's ee_site (arm.eeSite()) when the key
// is absent; throws naming the key path and listing the model's sites on a
// name it has no site of.
Site site(Params& p, const std::string& key, const ArmModel& arm);

// The entry the key names (fallback when the key is absent); throws naming
// the key path, with the registry's "unknown <what> 'x' (valid: ...)".
template <class Entry>
const Entry& oneOf(Params& p, const std::string& key, const std::string& fallback,
                   const Registry<Entry>& registry) {
  const std::string value = p.string(key, fallback);
  try {
    return registry.at(value);
  } catch (const std::invalid_argument& e) {
    fail(p.keyPath(key), e.what());
  }
}

}  // namespace mpc::keys
