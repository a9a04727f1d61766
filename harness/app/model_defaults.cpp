#include "harness/app/model_defaults.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "harness/loop/tasks/registry.h"

namespace mpc {

namespace {

// The keys a defaults file may hold (null: any value, which the config's own
// checks then judge); `tasks` holds one object per task type.
const nlohmann::json& schema() {
  static const nlohmann::json s = {
      {"about", nullptr},
      {"initial_q", nullptr},
      {"ocp", {{"weights", {{"state_w", nullptr}, {"torque_w", nullptr}}}}},
      {"disturbance", {{"body", nullptr}}},
      {"task", {{"type", nullptr}}},
      {"tasks", nullptr}};
  return s;
}

void check(const nlohmann::json& value, const nlohmann::json& allowed, const std::string& path,
           const std::string& file) {
  if (allowed.is_null()) return;
  if (!value.is_object())
    throw std::invalid_argument(file + ": " + path + ": must be an object (got " + value.dump() +
                                ")");
  for (const auto& [key, v] : value.items()) {
    const std::string key_path = path.empty() ? key : path + "." + key;
    if (!allowed.contains(key))
      throw std::invalid_argument(file + ": " + key_path + ": not a key of a model's defaults");
    check(v, allowed[key], key_path, file);
  }
}

// The document's values over the defaults', objects merged key by key.
void mergeOver(nlohmann::json& base, const nlohmann::json& over) {
  if (!base.is_object() || !over.is_object()) {
    base = over;
    return;
  }
  for (const auto& [key, v] : over.items()) {
    if (base.contains(key))
      mergeOver(base[key], v);
    else
      base[key] = v;
  }
}

}  // namespace

std::string modelDefaultsPath(const std::string& model_path) {
  return std::filesystem::path(model_path).replace_extension(".json").string();
}

nlohmann::json withModelDefaults(const nlohmann::json& doc, const std::string& model_path) {
  const std::string file = modelDefaultsPath(model_path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return doc;
  std::ifstream in(file);
  nlohmann::json defaults = nlohmann::json::parse(in, nullptr, false);
  if (defaults.is_discarded())
    throw std::invalid_argument(file + ": malformed JSON (the model's defaults)");
  check(defaults, schema(), "", file);
  const nlohmann::json tasks = defaults.value("tasks", nlohmann::json::object());
  if (!tasks.is_object())
    throw std::invalid_argument(file + ": tasks: must be an object of task types");
  for (const auto& [type, keys] : tasks.items()) {
    if (!taskTypes().find(type))
      throw std::invalid_argument(file + ": tasks." + type + ": not a task type");
    if (!keys.is_object())
      throw std::invalid_argument(file + ": tasks." + type + ": must be an object (got " +
                                  keys.dump() + ")");
  }
  defaults.erase("about");
  defaults.erase("tasks");
  nlohmann::json merged = defaults;
  mergeOver(merged, doc);
  if (!merged.contains("task")) merged["task"] = nlohmann::json::object();
  if (merged["task"].is_object()) {
    const nlohmann::json type = merged["task"].value("type", nlohmann::json(kDefaultTaskType));
    if (type.is_string() && tasks.contains(type.get<std::string>())) {
      nlohmann::json task = tasks[type.get<std::string>()];
      mergeOver(task, merged["task"]);
      merged["task"] = task;
    }
  }
  return merged;
}

}  // namespace mpc
