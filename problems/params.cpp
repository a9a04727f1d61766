#include "problems/params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mpc {

namespace {
std::string show(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

Params::Params(const nlohmann::json& j, std::string path) : j_(j), path_(std::move(path)) {
  if (!j_.is_object())
    throw std::invalid_argument((path_.empty() ? "the document" : path_) +
                                ": must be an object (got " + j_.dump() + ")");
}

std::string Params::keyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

const nlohmann::json* Params::find(const std::string& key, nlohmann::json::value_t type,
                                   const char* type_name) {
  read_.insert(key);
  auto it = j_.find(key);
  if (it == j_.end()) return nullptr;
  const bool number_ok = type == nlohmann::json::value_t::number_float && it->is_number();
  const bool int_ok =
      type == nlohmann::json::value_t::number_integer &&
      (it->is_number_integer() ||
       (it->is_number_float() && std::floor(it->get<double>()) == it->get<double>()));
  if (!(number_ok || int_ok || it->type() == type))
    throw std::invalid_argument(keyPath(key) + ": must be " + type_name + " (got " + it->dump() +
                                ")");
  return &*it;
}

double Params::number(const std::string& key, double fallback, double min, double max) {
  const auto* v = find(key, nlohmann::json::value_t::number_float, "a number");
  const double x = v ? v->get<double>() : fallback;
  if (!(x >= min && x <= max))
    throw std::invalid_argument(keyPath(key) + ": must be in [" + show(min) + ", " + show(max) +
                                "] (got " + show(x) + ")");
  return x;
}

int Params::integer(const std::string& key, int fallback, int min, int max) {
  const auto* v = find(key, nlohmann::json::value_t::number_integer, "an integer");
  const double x = v ? v->get<double>() : fallback;
  if (!(x >= min && x <= max))
    throw std::invalid_argument(keyPath(key) + ": must be an integer in [" + std::to_string(min) +
                                ", " + std::to_string(max) + "] (got " + show(x) + ")");
  return static_cast<int>(x);
}

bool Params::boolean(const std::string& key, bool fallback) {
  const auto* v = find(key, nlohmann::json::value_t::boolean, "true or false");
  return v ? v->get<bool>() : fallback;
}

std::string Params::string(const std::string& key, const std::string& fallback) {
  const auto* v = find(key, nlohmann::json::value_t::string, "a string");
  return v ? v->get<std::string>() : fallback;
}

Params Params::object(const std::string& key) {
  const auto* v = find(key, nlohmann::json::value_t::object, "an object");
  return Params(v ? *v : nlohmann::json::object(), keyPath(key));
}

const nlohmann::json& Params::raw(const std::string& key) {
  read_.insert(key);
  static const nlohmann::json absent;
  auto it = j_.find(key);
  if (it == j_.end()) return absent;
  // Null would read as absent, quietly taking the default for a value given.
  if (it->is_null())
    throw std::invalid_argument(keyPath(key) + ": must not be null (leave it out for the default)");
  return *it;
}

void Params::finish() const {
  for (const auto& item : j_.items())
    if (!read_.count(item.key()))
      throw std::invalid_argument(keyPath(item.key()) + ": unknown key");
}

}  // namespace mpc
