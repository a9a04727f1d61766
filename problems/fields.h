// Each parameter of a settings struct declared once, as a row of a table:
// key, type, default, bounds, unit and one line of doc (MuJoCo's mjxmacro.h
// tables are the model). The table reads a JSON object into the struct
// through Params (so an error names the key path), writes the struct back as
// JSON, and gives each row's documentation for the generated tables of
// configs/README.md. A key is written nowhere else.
//
//   static const auto table = FieldTable<S>()
//       .number("alpha", &S::alpha, 0.1, atLeast(0), "N m", "the constant step")
//       .boolean("reset_moments", &S::reset_moments, false, "zero the moments every solve");
//
// Rows are read in their order, so a bound given by another key (between(),
// notBelow()) names an earlier row.
#pragma once

#include <algorithm>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "problems/params.h"

namespace mpc {

// A number's bounds: [min, max], or [min, max) when open_max (max itself is
// rejected: read as max - 1e-12). min_key, max_key: the bound is that earlier
// row's value, and a default outside the bounds is lifted into them.
// not_below_key: the value must also be >= that earlier row's (an error, never lifted).
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool open_max = false;
  std::string min_key, max_key, not_below_key;
  Range notBelow(std::string key) const {
    Range r = *this;
    r.not_below_key = std::move(key);
    return r;
  }
};
inline Range in(double min, double max) { return {min, max, false, {}, {}, {}}; }
inline Range atLeast(double min) { return in(min, std::numeric_limits<double>::infinity()); }
inline Range below(double min, double max) { return {min, max, true, {}, {}, {}}; }
inline Range between(std::string min_key, double max) {
  return {-std::numeric_limits<double>::infinity(), max, false, std::move(min_key), {}, {}};
}
inline Range between(std::string min_key, std::string max_key) {
  Range r = between(std::move(min_key), 0.0);
  r.max_key = std::move(max_key);
  return r;
}

// One row as the generated docs show it; range and doc are markdown.
struct FieldDoc {
  std::string key;
  nlohmann::json default_value;  // as the table writes it
  std::string range;             // e.g. "[0, 1)", ">= 0", "integer in [0, 100]"
  std::string unit;              // empty: none
  std::string doc;
  bool operator==(const FieldDoc& o) const {
    return key == o.key && default_value == o.default_value && range == o.range &&
           unit == o.unit && doc == o.doc;
  }
  bool operator!=(const FieldDoc& o) const { return !(*this == o); }
};

// The shortest text that reads back as v ("1e-8", "0.002", "100", "1e9").
std::string showNumber(double v);
// A default as the docs show it: a number by showNumber, a string in quotes.
std::string showValue(const nlohmann::json& v);
// The doc's text for a Range (keys in backticks).
std::string describeRange(const Range& r);
// `"a"`, `"b"` or `"c"`: a choice's options for the docs.
std::string describeChoice(const std::vector<std::string>& names);
// "must be "a", "b" or "c" (got "x")" after the key path.
std::string choiceError(const std::string& key_path, const std::vector<std::string>& names,
                        const std::string& got);

template <class S>
class FieldTable {
 public:
  FieldTable& number(const std::string& key, double S::*member, double fallback, Range range,
                     const std::string& unit, const std::string& doc) {
    double S::*lo = range.min_key.empty() ? nullptr : numberRow(range.min_key);
    double S::*hi = range.max_key.empty() ? nullptr : numberRow(range.max_key);
    double S::*not_below = range.not_below_key.empty() ? nullptr : numberRow(range.not_below_key);
    const double max = range.open_max ? range.max - 1e-12 : range.max;
    Row row{{key, fallback, describeRange(range), unit, doc}, nullptr, nullptr, member};
    row.read = [=](Params& p, S& s) {
      const double min_now = lo ? s.*lo : range.min, max_now = hi ? s.*hi : max;
      const double x = p.number(key, std::clamp(fallback, min_now, max_now), min_now, max_now);
      if (not_below && x < s.*not_below)
        throw std::invalid_argument(p.keyPath(key) + ": must be >= " + range.not_below_key);
      s.*member = x;
    };
    row.write = [=](const S& s, nlohmann::json& j) { j[key] = s.*member; };
    rows_.push_back(std::move(row));
    return *this;
  }
  FieldTable& integer(const std::string& key, int S::*member, int fallback, int min, int max,
                      const std::string& unit, const std::string& doc) {
    const std::string range = "integer in [" + showNumber(min) + ", " + showNumber(max) + "]";
    Row row{{key, fallback, range, unit, doc}, nullptr, nullptr, nullptr};
    row.read = [=](Params& p, S& s) { s.*member = p.integer(key, fallback, min, max); };
    row.write = [=](const S& s, nlohmann::json& j) { j[key] = s.*member; };
    rows_.push_back(std::move(row));
    return *this;
  }
  FieldTable& boolean(const std::string& key, bool S::*member, bool fallback,
                      const std::string& doc) {
    Row row{{key, fallback, "`true` or `false`", "", doc}, nullptr, nullptr, nullptr};
    row.read = [=](Params& p, S& s) { s.*member = p.boolean(key, fallback); };
    row.write = [=](const S& s, nlohmann::json& j) { j[key] = s.*member; };
    rows_.push_back(std::move(row));
    return *this;
  }
  // A string naming one of options, held as its value E.
  template <class E>
  FieldTable& choice(const std::string& key, E S::*member, E fallback,
                     std::vector<std::pair<std::string, E>> options, const std::string& doc) {
    std::vector<std::string> names;
    for (const auto& option : options) names.push_back(option.first);
    const auto nameOf = [options](E v) {
      for (const auto& [name, value] : options)
        if (value == v) return name;
      throw std::logic_error("a choice's value has no name");
    };
    Row row{{key, nameOf(fallback), describeChoice(names), "", doc}, nullptr, nullptr, nullptr};
    row.read = [=](Params& p, S& s) {
      const std::string name = p.string(key, nameOf(fallback));
      for (const auto& [n, value] : options)
        if (n == name) {
          s.*member = value;
          return;
        }
      throw std::invalid_argument(choiceError(p.keyPath(key), names, name));
    };
    row.write = [=](const S& s, nlohmann::json& j) { j[key] = nameOf(s.*member); };
    rows_.push_back(std::move(row));
    return *this;
  }

  // Every row's key from p (its default when absent) into a struct of the
  // defaults. Unknown keys are the caller's (p.finish()): an augmented
  // solver hands them on to its inner solver.
  S read(Params& p) const {
    S s{};
    for (const Row& row : rows_) row.read(p, s);
    return s;
  }
  // read() of j, whose every key must be the table's.
  S read(const nlohmann::json& j, const std::string& path) const {
    Params p(j, path);
    S s = read(p);
    p.finish();
    return s;
  }
  S defaults() const { return read(nlohmann::json::object(), ""); }
  void write(const S& s, nlohmann::json& j) const {
    for (const Row& row : rows_) row.write(s, j);
  }
  nlohmann::json write(const S& s) const {
    nlohmann::json j = nlohmann::json::object();
    write(s, j);
    return j;
  }
  std::vector<FieldDoc> docs() const {
    std::vector<FieldDoc> docs;
    for (const Row& row : rows_) docs.push_back(row.doc);
    return docs;
  }
  std::vector<std::string> keys() const {
    std::vector<std::string> keys;
    for (const Row& row : rows_) keys.push_back(row.doc.key);
    return keys;
  }

 private:
  struct Row {
    FieldDoc doc;
    std::function<void(Params&, S&)> read;
    std::function<void(const S&, nlohmann::json&)> write;
    double S::*number;  // a number row's member, for the bounds that name it
  };
  double S::*numberRow(const std::string& key) const {
    for (const Row& row : rows_)
      if (row.doc.key == key && row.number) return row.number;
    throw std::logic_error("a bound names '" + key + "', which is no earlier number row");
  }
  std::vector<Row> rows_;
};

}  // namespace mpc
