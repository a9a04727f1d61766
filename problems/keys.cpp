#include "problems/keys.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace mpc::keys {

std::string resolvePath(const std::string& path, const std::string& base_dir) {
  namespace fs = std::filesystem;
  fs::path p(path);
  if (p.is_relative()) p = fs::path(base_dir.empty() ? "." : base_dir) / p;
  return fs::absolute(p).lexically_normal().string();
}

std::string show(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void fail(const std::string& key_path, const std::string& what) {
  throw std::invalid_argument(key_path + ": " + what);
}

double positive(Params& p, const std::string& key, double fallback, double max) {
  const double inf = std::numeric_limits<double>::infinity();
  const double x = p.number(key, fallback, -inf, inf);
  if (!(x > 0 && x <= max))
    fail(p.keyPath(key), "must be in (0, " + show(max) + "] (got " + show(x) + ")");
  return x;
}

std::optional<Eigen::Quaterniond> unitQuaternion(Params& p, const std::string& key) {
  const Vec q = vector(p, key, Vec(), 4);
  if (q.size() == 0) return std::nullopt;
  if (!(std::abs(q.norm() - 1) <= 1e-6))
    fail(p.keyPath(key), "must be a unit quaternion [w, x, y, z] (norm within 1e-6 of 1, got " +
                             show(q.norm()) + ")");
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

Site site(Params& p, const std::string& key, const ArmModel& arm) {
  if (!p.has(key)) return {arm.eeSite(), ""};
  const std::string name = p.string(key, "");
  const mjModel* m = arm.mj();
  const int id = mj_name2id(m, mjOBJ_SITE, name.c_str());
  if (id < 0) {
    std::string sites;
    for (int s = 0; s < m->nsite; ++s) {
      const char* n = mj_id2name(m, mjOBJ_SITE, s);
      sites += (s ? ", " : "") + std::string(n ? n : "#" + std::to_string(s));
    }
    fail(p.keyPath(key), "no site named '" + name + "' in model " + arm.path() + " (sites: " +
                             sites + ")");
  }
  return {id, name};
}

void require(Params& p, const std::string& key) {
  if (!p.has(key)) fail(p.keyPath(key), "required (it has no default)");
}

Vec vector(Params& p, const std::string& key, const Vec& fallback, int size) {
  const nlohmann::json& j = p.raw(key);
  if (j.is_null()) return fallback;
  if (!j.is_array() || static_cast<int>(j.size()) != size)
    fail(p.keyPath(key),
         "must be an array of " + std::to_string(size) + " numbers (got " + j.dump() + ")");
  Vec v(size);
  for (int i = 0; i < size; ++i) {
    if (!j[i].is_number())
      fail(p.keyPath(key) + "[" + std::to_string(i) + "]",
           "must be a number (got " + j[i].dump() + ")");
    v[i] = j[i].get<double>();
  }
  return v;
}

Vec nonNegativeVector(Params& p, const std::string& key, const Vec& fallback, int size) {
  const Vec v = vector(p, key, fallback, size);
  if (v.size() != size)
    fail(p.keyPath(key), "has no default for this model (give its " + std::to_string(size) +
                             " entries)");
  for (int i = 0; i < size; ++i)
    if (!(v[i] >= 0))
      fail(p.keyPath(key) + "[" + std::to_string(i) + "]", "must be >= 0 (got " + show(v[i]) + ")");
  return v;
}

}  // namespace mpc::keys
