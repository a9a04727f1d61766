// A model's defaults, from the file beside it (problems/models/NAME.json next
// to NAME.xml; configs/README.md, "Model defaults"): its initial
// configuration, state and torque weights, the body the pushes act on, its
// default task type and a reachable task of each type. They are data, so that
// a new arm needs no code.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mpc {

// NAME.json beside NAME.xml.
std::string modelDefaultsPath(const std::string& model_path);

// The config document with the model's defaults under it: every key the
// document gives wins; the task object takes the defaults of its type
// (`task.type`, else the defaults' `task.type`) under its own keys. The
// document unchanged when the model has no defaults file. Throws
// std::invalid_argument naming the defaults file and the key when the file
// is malformed or holds a key it may not.
nlohmann::json withModelDefaults(const nlohmann::json& doc, const std::string& model_path);

}  // namespace mpc
