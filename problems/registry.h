// A named list of entries, the one shape of every extension list (solvers,
// task types, dynamics providers, cost terms): an entry is a line in its
// table, looked up by name with the same error everywhere.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mpc {

// Entry has a `name` convertible to std::string_view.
template <class Entry>
class Registry {
 public:
  // what: the entries' kind in errors, e.g. "solver".
  Registry(const char* what, std::vector<Entry> entries)
      : what_(what), entries_(std::move(entries)) {}

  const std::vector<Entry>& entries() const { return entries_; }
  std::vector<std::string> names() const {
    std::vector<std::string> names;
    for (const Entry& e : entries_) names.emplace_back(e.name);
    return names;
  }
  // "a, b, c": the names for an error message.
  std::string joinedNames() const {
    std::string s;
    for (const Entry& e : entries_) s += (s.empty() ? "" : ", ") + std::string(e.name);
    return s;
  }
  // nullptr when there is none of that name.
  const Entry* find(std::string_view name) const {
    for (const Entry& e : entries_)
      if (std::string_view(e.name) == name) return &e;
    return nullptr;
  }
  // Throws std::invalid_argument listing the valid names.
  const Entry& at(std::string_view name) const {
    if (const Entry* e = find(name)) return *e;
    throw std::invalid_argument("unknown " + std::string(what_) + " '" + std::string(name) +
                                "' (valid: " + joinedNames() + ")");
  }

 private:
  const char* what_;
  std::vector<Entry> entries_;
};

}  // namespace mpc
