// Name -> parser for every task type (`task.type`), so that the config loader
// never includes a concrete task.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "harness/loop/tasks/task.h"
#include "problems/fields.h"
#include "problems/params.h"
#include "problems/registry.h"

namespace mpc {

// The type of a task object without `task.type` (nor one in the model's defaults).
inline const char* const kDefaultTaskType = "circle";

// One line of harness/loop/tasks/registry.cpp's table.
struct TaskType {
  const char* name;  // the task object's "type"
  // Reads the type's own keys (relative file names resolve against base_dir).
  std::unique_ptr<Task> (*parse)(Params& keys, const std::string& base_dir);
  std::vector<KeyDoc> keys;  // as configs/README.md's task table shows them
};

const Registry<TaskType>& taskTypes();
// Their keys as configs/README.md's markdown table (`mpcbench list --markdown tasks`).
std::string taskTypeTable();

// taskTypes().names().
std::vector<std::string> taskTypeNames();
// Reads the type's own keys from the task object (relative file names resolve
// against base_dir); throws std::invalid_argument naming the key, or listing
// the valid types. The caller's keys.finish() rejects keys of other types.
std::unique_ptr<Task> makeTask(const std::string& type, Params& keys, const std::string& base_dir);

}  // namespace mpc
