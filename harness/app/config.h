// Reading a config document into the run's settings (harness/loop/settings.h):
// the file, the --set overrides and the model's defaults. Parsing checks
// everything a run needs, the model file included, so a run never starts on
// bad input.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/loop/settings.h"
#include "problems/fields.h"

namespace mpc {

// Parses a config document; relative model paths resolve against base_dir.
// Throws InputError naming the key path ("ocp.dt_s: must be in (0, 1] (got -1)").
Config parseConfig(const nlohmann::json& doc, const std::string& base_dir);

// The resolved config, every default filled in, as the metrics echo it;
// parseConfig accepts it back.
nlohmann::json toJson(const Config& config);

// Every key's row of the tables parseConfig reads and toJson writes, in their
// order: configs/README.md's key table is generated from them.
std::vector<FieldDoc> configKeyDocs();
// Those rows as configs/README.md's markdown table (`mpcbench list --config-markdown`).
std::string configKeyTable();

// Applies "key.path=value" to doc: value is JSON, or a plain string when it is
// not valid JSON. A list's entry is key[i] ("ocp.costs[0].weight=300", the
// spelling of the errors' key paths). Creates missing objects on the path;
// returns the key path. Throws InputError on a malformed assignment, a path
// through a non-object, or an entry the list does not have.
std::string applyOverride(nlohmann::json& doc, const std::string& assignment);

// Reads the file, applies the overrides in order, parses. Errors name the file
// and the key path, and mark the keys that came from --set.
Config loadConfig(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace mpc
