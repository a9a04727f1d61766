#include "harness/loop/tasks/trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "problems/keys.h"

namespace mpc {

namespace {

const char* const kColumns[] = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};
// A quaternion written with 6 digits is unit to ~1e-6; further off is not a
// rotation someone meant.
const double kUnitTolerance = 1e-3;

std::string trimmed(const std::string& s) {
  const size_t first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  size_t start = 0;
  for (size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
    out.push_back(trimmed(line.substr(start, comma - start)));
  out.push_back(trimmed(line.substr(start)));
  return out;
}

}  // namespace

TrajectoryFile readTrajectoryFile(const std::string& path) {
  std::error_code ec;
  std::ifstream in(path);
  if (!std::filesystem::is_regular_file(path, ec) || !in)
    throw std::invalid_argument(path + ": cannot be read");
  auto fail = [&](int line, const std::string& where, const std::string& what) {
    throw std::invalid_argument(path + ": line " + std::to_string(line) +
                                (where.empty() ? "" : ", column " + where) + ": " + what);
  };
  TrajectoryFile file;
  size_t columns = 0;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    const std::string content = trimmed(text);
    if (content.empty() || content[0] == '#') continue;
    const std::vector<std::string> f = fields(content);
    if (columns == 0) {  // the header
      const bool plain = f.size() == 4, oriented = f.size() == 8;
      bool named = plain || oriented;
      for (size_t i = 0; named && i < f.size(); ++i) named = f[i] == kColumns[i];
      if (!named)
        fail(line, "", "the header must be t,x,y,z or t,x,y,z,qw,qx,qy,qz (got '" + content + "')");
      columns = f.size();
      file.has_orientation = oriented;
      continue;
    }
    if (f.size() != columns)
      fail(line, "", "has " + std::to_string(f.size()) + " fields, the header " +
                         std::to_string(columns));
    double v[8] = {};
    for (size_t i = 0; i < columns; ++i) {
      const char* begin = f[i].c_str();
      char* end = nullptr;
      v[i] = std::strtod(begin, &end);
      if (f[i].empty() || *end != '\0' || !std::isfinite(v[i]))
        fail(line, kColumns[i], "not a finite number (got '" + f[i] + "')");
    }
    TrajectorySample sample;
    sample.t_s = v[0];
    if (file.samples.empty() && !(sample.t_s >= 0))
      fail(line, "t", "must be >= 0 (got " + f[0] + ")");
    if (!file.samples.empty() && !(sample.t_s > file.samples.back().t_s))
      fail(line, "t", "must be greater than the previous sample's " +
                          keys::show(file.samples.back().t_s) + " (got " + f[0] + ")");
    sample.position_m = Eigen::Vector3d(v[1], v[2], v[3]);
    if (file.has_orientation) {
      Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);
      if (!(std::abs(q.norm() - 1) <= kUnitTolerance))
        fail(line, "qw", "the quaternion (qw, qx, qy, qz) must be unit (its norm is " +
                             keys::show(q.norm()) + ")");
      sample.orientation = q.normalized();
    }
    file.samples.push_back(sample);
  }
  if (columns == 0) throw std::invalid_argument(path + ": no header line (t,x,y,z)");
  if (file.samples.empty()) throw std::invalid_argument(path + ": no samples after the header");
  return file;
}

TrajectoryTask::TrajectoryTask(std::string path, TrajectoryFile file)
    : path_(std::move(path)), file_(std::move(file)) {}

size_t TrajectoryTask::segment(double s, double& fraction) const {
  const std::vector<TrajectorySample>& v = file_.samples;
  const auto next = std::upper_bound(v.begin(), v.end(), s,
                                     [](double t, const TrajectorySample& x) { return t < x.t_s; });
  fraction = 0;
  if (next == v.begin()) return 0;
  const size_t i = static_cast<size_t>(next - v.begin()) - 1;
  if (next != v.end()) fraction = (s - v[i].t_s) / (next->t_s - v[i].t_s);
  return i;
}

Eigen::Vector3d TrajectoryTask::position(double s) const {
  double f;
  const size_t i = segment(s, f);
  const Eigen::Vector3d& p = file_.samples[i].position_m;
  if (f == 0) return p;
  return p + f * (file_.samples[i + 1].position_m - p);
}

Eigen::Quaterniond TrajectoryTask::orientation(double s) const {
  double f;
  const size_t i = segment(s, f);
  const Eigen::Quaterniond& q = file_.samples[i].orientation;
  if (f == 0) return q;
  return q.slerp(f, file_.samples[i + 1].orientation);
}

nlohmann::json TrajectoryTask::keys() const { return {{"file", path_}}; }

std::unique_ptr<Task> parseTrajectoryTask(Params& p, const std::string& base_dir) {
  keys::require(p, "file");
  const std::string resolved = keys::resolvePath(p.string("file", ""), base_dir);
  try {
    return std::make_unique<TrajectoryTask>(resolved, readTrajectoryFile(resolved));
  } catch (const std::invalid_argument& e) {
    keys::fail(p.keyPath("file"), e.what());
  }
}

}  // namespace mpc
