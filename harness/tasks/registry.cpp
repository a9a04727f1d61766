#include "harness/tasks/registry.h"

#include <stdexcept>
#include <utility>

#include "harness/tasks/circle.h"
#include "harness/tasks/figure_eight.h"
#include "harness/tasks/trajectory.h"
#include "harness/tasks/waypoints.h"

namespace mpc {

namespace {
using Parser = std::unique_ptr<Task> (*)(Params&, const std::string&);
const std::vector<std::pair<std::string, Parser>>& parsers() {
  static const std::vector<std::pair<std::string, Parser>> table = {
      {"circle", parseCircleTask},
      {"figure_eight", parseFigureEightTask},
      {"waypoints", parseWaypointsTask},
      {"trajectory", parseTrajectoryTask},
  };
  return table;
}
}  // namespace

std::vector<std::string> taskTypeNames() {
  std::vector<std::string> names;
  for (const auto& p : parsers()) names.push_back(p.first);
  return names;
}

std::unique_ptr<Task> makeTask(const std::string& type, Params& keys,
                               const std::string& base_dir) {
  for (const auto& p : parsers())
    if (p.first == type) return p.second(keys, base_dir);
  std::string valid;
  for (const auto& n : taskTypeNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown task type '" + type + "' (valid: " + valid + ")");
}

}  // namespace mpc
