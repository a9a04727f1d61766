#include "harness/output.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "harness/config.h"

namespace mpc {

void writeFilesAtomically(const std::vector<OutputFile>& files) {
  namespace fs = std::filesystem;
  std::error_code ec;
  size_t written = 0, renamed = 0;
  const auto undo = [&] {
    for (size_t i = 0; i < written; ++i)
      fs::remove(i < renamed ? files[i].path : files[i].path + ".tmp", ec);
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
    const std::string tmp = f.path + ".tmp";
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out.is_open()) failed(f.path, std::strerror(errno));
    out << f.content;
    out.close();
    if (!out) {
      const std::string why = std::strerror(errno);
      fs::remove(tmp, ec);
      failed(f.path, why);
    }
  }
  for (; renamed < files.size(); ++renamed) {
    fs::rename(files[renamed].path + ".tmp", files[renamed].path, ec);
    if (ec) failed(files[renamed].path, ec.message());
  }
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

std::string timeSeriesCsv(const std::vector<CycleRecord>& cycles) {
  std::string csv =
      "t_s,target_x_m,target_y_m,target_z_m,ee_x_m,ee_y_m,ee_z_m,tracking_error_mm,"
      "running_cost,ee_tracking_cost,state_reg_cost,torque_reg_cost,solve_time_us,iterations,"
      "force_x_n,force_y_n,force_z_n,deadline_miss,saturated\n";
  csv.reserve(csv.size() + 240 * cycles.size());
  char row[512];
  for (const CycleRecord& c : cycles) {
    std::snprintf(row, sizeof row,
                  "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%d,%.9g,%.9g,"
                  "%.9g,%d,%d\n",
                  c.t_s, c.target_m.x(), c.target_m.y(), c.target_m.z(), c.ee_m.x(), c.ee_m.y(),
                  c.ee_m.z(), c.tracking_error_mm, c.cost.total(), c.cost.ee_tracking,
                  c.cost.state_reg, c.cost.torque_reg, c.solve_time_us, c.iterations, c.force_n.x(),
                  c.force_n.y(), c.force_n.z(), c.deadline_miss, c.saturated);
    csv += row;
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
