#include "harness/output.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace mpc {

void writeFileAtomically(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw std::runtime_error(path + ": cannot create its directory: " + ec.message());
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << content;
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      throw std::runtime_error(path + ": cannot be written");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot be written (rename failed)");
  }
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
