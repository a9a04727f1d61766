#include "tests/fuzz/inputs.h"

#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "harness/app/config.h"
#include "harness/loop/tasks/trajectory.h"
#include "problems/model.h"

namespace mpc::fuzz {

namespace {

// A directory of this process's own: parallel test processes do not share
// files, and a relative model path in a fuzzed config finds nothing another
// process left there.
class ScratchDir {
 public:
  ScratchDir() {
    std::string name = (std::filesystem::temp_directory_path() / "mpcbench-fuzz-XXXXXX").string();
    if (!mkdtemp(name.data())) throw std::runtime_error("cannot create a directory like " + name);
    path_ = name;
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  std::string write(const std::string& name, std::string_view bytes) const {
    const std::string path = (path_ / name).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) throw std::runtime_error("cannot write " + path);
    return path;
  }

 private:
  std::filesystem::path path_;
};

std::string writeScratch(const std::string& name, std::string_view bytes) {
  static const ScratchDir dir;
  return dir.write(name, bytes);
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

void loadConfigBytes(std::string_view bytes) {
  const std::string set = "--set ";
  std::string doc;
  std::vector<std::string> overrides;
  std::istringstream lines{std::string(bytes)};
  for (std::string line; std::getline(lines, line);) {
    if (startsWith(line, set))
      overrides.push_back(line.substr(set.size()));
    else
      doc += line + "\n";
  }
  const std::string path = writeScratch("config.json", doc);
  nlohmann::json resolved;
  try {
    resolved = toJson(loadConfig(path, overrides));
  } catch (const InputError& e) {
    if (!startsWith(e.what(), path + ": "))
      throw std::logic_error(std::string("an InputError that does not name the file: ") +
                             e.what());
    return;
  }
  if (toJson(parseConfig(resolved, "")) != resolved)
    throw std::logic_error("the resolved config does not parse back to itself: " +
                           resolved.dump());
}

void loadModelBytes(std::string_view bytes) {
  const std::string path = writeScratch("model.xml", bytes);
  try {
    ArmModel::load(path);
  } catch (const std::runtime_error& e) {
    if (!startsWith(e.what(), "model file " + path + ": "))
      throw std::logic_error(std::string("a model error that does not name the file: ") +
                             e.what());
  }
}

void loadTrajectoryBytes(std::string_view bytes) {
  const std::string path = writeScratch("trajectory.csv", bytes);
  TrajectoryFile file;
  try {
    file = readTrajectoryFile(path);
  } catch (const std::invalid_argument& e) {
    if (!startsWith(e.what(), path + ": "))
      throw std::logic_error(std::string("an error that does not name the file: ") + e.what());
    return;
  }
  const TrajectoryTask task(path, file);
  const double end = file.samples.back().t_s;
  for (double s : {-1.0, 0.0, 0.5 * end, end, end + 1}) {
    if (!task.position(s).allFinite())
      throw std::logic_error("a trajectory that read gave a non-finite position");
    if (!(std::abs(task.orientation(s).norm() - 1) < 1e-9))
      throw std::logic_error("a trajectory that read gave a quaternion that is not unit");
  }
}

}  // namespace mpc::fuzz
