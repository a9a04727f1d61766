// Typed reads from a JSON object with errors that name the key path, so a
// solver's parameters and the harness's configs fail the same clear way.
// Every key must be read: finish() rejects the ones nobody asked for.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace mpc {

class Params {
 public:
  // path: where j sits in the whole document, e.g. "solver.params".
  Params(const nlohmann::json& j, std::string path);

  double number(const std::string& key, double fallback, double min, double max);
  int integer(const std::string& key, int fallback, int min, int max);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  bool has(const std::string& key) const { return j_.contains(key); }
  // The sub-object at key ({} when absent), marked as read.
  Params object(const std::string& key);
  // The value at key, unchecked, marked as read; null when absent (a null
  // value is an error).
  const nlohmann::json& raw(const std::string& key);
  std::string keyPath(const std::string& key) const;
  // Throws std::invalid_argument naming the first key that was never read.
  void finish() const;

 private:
  const nlohmann::json* find(const std::string& key, nlohmann::json::value_t type,
                             const char* type_name);
  nlohmann::json j_;
  std::string path_;
  std::set<std::string> read_;
};

}  // namespace mpc
