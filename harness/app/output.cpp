#include "harness/app/output.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <stdexcept>

#include "harness/app/config.h"

namespace mpc {

namespace {
// A temporary beside path, this process's own: created exclusively and never
// through a link, so neither a link at the name nor a concurrent run with the
// same --out can redirect or remove what this one writes.
std::string temporaryFor(const std::string& path) {
  return path + ".tmp." + std::to_string(getpid());
}

// Writes content to a new file at tmp; returns "" or why it failed (the
// file, if it was created, removed again).
std::string writeNew(const std::string& tmp, const std::string& content) {
  const int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) return std::strerror(errno);
  std::string why;
  for (size_t done = 0; done < content.size() && why.empty();) {
    const ssize_t n = write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno != EINTR) why = std::strerror(errno);
    if (n > 0) done += static_cast<size_t>(n);
  }
  // Flushed before the rename: a write error that the filesystem reports
  // only when the data goes out (a full disk under delayed allocation, NFS)
  // fails here, and a crash after the rename leaves the new content rather
  // than an empty file.
  if (why.empty() && fsync(fd) != 0) why = std::strerror(errno);
  if (close(fd) != 0 && why.empty()) why = std::strerror(errno);
  if (!why.empty()) unlink(tmp.c_str());
  return why;
}
}  // namespace

void writeFilesAtomically(const std::vector<OutputFile>& files) {
  namespace fs = std::filesystem;
  std::error_code ec;
  size_t written = 0, renamed = 0;
  const auto undo = [&] {
    for (size_t i = 0; i < written; ++i)
      fs::remove(i < renamed ? files[i].path : temporaryFor(files[i].path), ec);
  };
  const auto failed = [&](const std::string& path, const std::string& why) {
    undo();
    throw std::runtime_error(path + ": cannot be written: " + why);
  };
  for (; written < files.size(); ++written) {
    const OutputFile& f = files[written];
    const fs::path target(f.path);
    if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
    if (ec) failed(f.path, "cannot create its directory: " + ec.message());
    const std::string why = writeNew(temporaryFor(f.path), f.content);
    if (!why.empty()) failed(f.path, why);
  }
  for (; renamed < files.size(); ++renamed) {
    fs::rename(temporaryFor(files[renamed].path), files[renamed].path, ec);
    if (ec) failed(files[renamed].path, ec.message());
  }
}

nlohmann::json& stampResult(nlohmann::json& doc, const std::string& kind) {
  for (const auto& [name, schema] : kResultSchemas)
    if (kind == name) {
      doc["kind"] = kind;
      doc["schema"] = schema;
      return doc;
    }
  throw std::logic_error("stampResult: no result kind '" + kind + "'");
}

void checkResult(const nlohmann::json& doc, const std::string& kind, const std::string& path,
                 const std::string& what) {
  const std::string where = what + " " + path + ": ";
  if (!doc.is_object()) throw InputError(where + "not a result file (not a JSON object)");
  const auto k = doc.find("kind");
  if (k == doc.end() || !k->is_string())
    throw InputError(where + "kind: missing (not a result file of mpcbench, or an old one)");
  if (*k != kind)
    throw InputError(where + "kind: is \"" + k->get<std::string>() + "\", expected \"" + kind +
                     "\"");
  int expected = 0;
  for (const auto& [name, schema] : kResultSchemas)
    if (kind == name) expected = schema;
  const auto s = doc.find("schema");
  if (s == doc.end() || !s->is_number_integer() || s->get<long>() != expected)
    throw InputError(where + "schema: is " + (s == doc.end() ? "missing" : s->dump()) +
                     ", this mpcbench reads " + std::to_string(expected) +
                     " (rerun the run with this build)");
}

void checkOutputPath(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).filename().empty())
    throw InputError(what + " '" + path + "': must name a file");
  std::error_code ec;
  const fs::file_status s = fs::symlink_status(path, ec);
  if (fs::exists(s) && !fs::is_regular_file(s))
    throw InputError(what + " " + path + ": exists and is not a regular file");
}

std::string timeSeriesCsv(const std::vector<CycleRecord>& cycles, const std::vector<Cost>& terms,
                          const std::vector<double>& torques_nm,
                          const std::vector<double>& positions_rad, int nv) {
  std::vector<int> by_name(terms.size());
  std::iota(by_name.begin(), by_name.end(), 0);
  std::sort(by_name.begin(), by_name.end(),
            [&](int a, int b) { return terms[a].name() < terms[b].name(); });
  std::string csv =
      "t_s,target_x_m,target_y_m,target_z_m,ee_x_m,ee_y_m,ee_z_m,tracking_error_mm,running_cost";
  for (int i : by_name) csv += "," + terms[i].name() + "_cost";
  csv += ",solve_time_us,iterations,force_x_n,force_y_n,force_z_n,deadline_miss,saturated";
  for (int j = 0; j < nv; ++j) csv += ",torque_" + std::to_string(j) + "_nm";
  for (int j = 0; j < nv; ++j) csv += ",q_" + std::to_string(j) + "_rad";
  csv += "\n";
  csv.reserve(csv.size() + (240 + 16 * terms.size() + 32 * nv) * cycles.size());
  char row[512];
  for (size_t i = 0; i < cycles.size(); ++i) {
    const CycleRecord& c = cycles[i];
    std::snprintf(row, sizeof row, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", c.t_s,
                  c.target_m.x(), c.target_m.y(), c.target_m.z(), c.ee_m.x(), c.ee_m.y(),
                  c.ee_m.z(), c.tracking_error_mm, c.cost.total());
    csv += row;
    for (int t : by_name) {
      std::snprintf(row, sizeof row, ",%.9g", c.cost[t]);
      csv += row;
    }
    std::snprintf(row, sizeof row, ",%.6g,%d,%.9g,%.9g,%.9g,%d,%d", c.solve_time_us, c.iterations,
                  c.force_n.x(), c.force_n.y(), c.force_n.z(), c.deadline_miss, c.saturated);
    csv += row;
    for (int j = 0; j < nv; ++j) {
      std::snprintf(row, sizeof row, ",%.9g", torques_nm[i * nv + j]);
      csv += row;
    }
    for (int j = 0; j < nv; ++j) {
      std::snprintf(row, sizeof row, ",%.9g", positions_rad[i * nv + j]);
      csv += row;
    }
    csv += '\n';
  }
  return csv;
}

std::string defaultOutputPath(const std::string& config_path, const std::string& suffix) {
  const std::string stem = std::filesystem::path(config_path).stem().string();
  return (std::filesystem::path("results") / "latest" / (stem + suffix + ".json")).string();
}

std::string timeSeriesPath(const std::string& metrics_path) {
  return std::filesystem::path(metrics_path).replace_extension(".csv").string();
}

}  // namespace mpc
