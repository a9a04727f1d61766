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
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "problems/keys.h"
#include "problems/params.h"

namespace mpc {

// A number's bounds: [min, max], (min, max] when open_min, or [min, max)
// when open_max (max itself is rejected: read as max - 1e-12). min_key,
// max_key: the bound is that earlier row's value, and a default outside the
// bounds is lifted into them. not_below_key: the value must also be >= that
// earlier row's (an error, never lifted).
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool open_max = false;
  std::string min_key, max_key, not_below_key;
  bool open_min = false;
  Range notBelow(std::string key) const {
    Range r = *this;
    r.not_below_key = std::move(key);
    return r;
  }
};
inline Range in(double min, double max) { return {min, max, false, {}, {}, {}}; }
inline Range atLeast(double min) { return in(min, std::numeric_limits<double>::infinity()); }
inline Range below(double min, double max) { return {min, max, true, {}, {}, {}}; }
// (0, max]: time steps, durations, deadlines and scales.
inline Range positiveUpTo(double max) {
  Range r = in(0, max);
  r.open_min = true;
  return r;
}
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
  nlohmann::json default_value;  // as the table writes it; null when default_text says it
  std::string range;             // e.g. "[0, 1)", ">= 0", "integer in [0, 100]"
  std::string unit;              // empty: none
  std::string doc;
  std::string default_text;  // markdown, for a default no single value states (derived, the model's)
  bool operator==(const FieldDoc& o) const {
    return key == o.key && default_value == o.default_value && range == o.range &&
           unit == o.unit && doc == o.doc && default_text == o.default_text;
  }
  bool operator!=(const FieldDoc& o) const { return !(*this == o); }
};

// A row's default: a value, or one derived from the rows read before it
// (text says how, for the docs).
template <class S, class T>
struct Default {
  Default(T v) : value(std::move(v)) {}  // NOLINT(google-explicit-constructor): a plain default
  Default(std::string how, std::function<T(const S&)> from)
      : text(std::move(how)), of(std::move(from)) {}
  T at(const S& s) const { return of ? of(s) : value; }
  T value{};
  std::string text;
  std::function<T(const S&)> of;
};

// The shortest text that reads back as v ("1e-8", "0.002", "100", "1e9").
std::string showNumber(double v);
// A default as the docs show it: a number by showNumber, a string in quotes.
std::string showValue(const nlohmann::json& v);
// The doc's text for a Range (keys in backticks).
std::string describeRange(const Range& r);
// `"a"`, `"b"` or `"c"`: a choice's options for the docs.
std::string describeChoice(const std::vector<std::string>& names);
// A key a registry entry reads with Params rather than through a field
// table (a constraint family's, a task type's), as configs/README.md's
// generated tables document it; markdown.
struct KeyDoc {
  const char* key;  // "margin_rad", "planes[j].normal"
  const char* default_text;
  const char* unit;  // "" for none
  const char* meaning;
};

// One row of a markdown table, each | inside a cell escaped.
std::string markdownRow(const std::vector<std::string>& cells);
// A row's default as a table shows it: its text, else its value in backticks.
std::string defaultCell(const FieldDoc& f);

// "must be "a", "b" or "c" (got "x")" after the key path.
std::string choiceError(const std::string& key_path, const std::vector<std::string>& names,
                        const std::string& got);

// A row names its member by a pointer to it (&S::alpha) or, for a struct
// whose sections nest, by an accessor that works on S& and const S&
// (MPC_FIELD(plant.payload_kg)).
#define MPC_FIELD(member) [](auto& s_) -> auto& { return s_.member; }

template <class S>
class FieldTable {
 public:
  using Read = std::function<void(Params&, S&)>;
  using Write = std::function<void(const S&, nlohmann::json&)>;

  template <class Get>
  FieldTable& number(const std::string& key, Get get, Default<S, double> fallback, Range range,
                     const std::string& unit, const std::string& doc) {
    const auto lo = boundOf(range.min_key), hi = boundOf(range.max_key),
               not_below = boundOf(range.not_below_key);
    const double max = range.open_max ? range.max - 1e-12 : range.max;
    Row row{doc_(key, fallback, describeRange(range), unit, doc), nullptr, nullptr, nullptr};
    row.read = [=](Params& p, S& s) {
      const double min_now = lo ? lo(s) : range.min, max_now = hi ? hi(s) : max;
      const double x = range.open_min ? keys::positive(p, key, fallback.at(s), max_now)
                                      : p.number(key, std::clamp(fallback.at(s), min_now, max_now),
                                                 min_now, max_now);
      if (not_below && x < not_below(s))
        throw std::invalid_argument(p.keyPath(key) + ": must be >= " + range.not_below_key);
      std::invoke(get, s) = x;
    };
    row.write = [=](const S& s, nlohmann::json& j) { j[key] = std::invoke(get, s); };
    row.value = [=](const S& s) { return static_cast<double>(std::invoke(get, s)); };
    rows_.push_back(std::move(row));
    return *this;
  }
  template <class Get>
  FieldTable& integer(const std::string& key, Get get, int fallback, int min, int max,
                      const std::string& unit, const std::string& doc) {
    const std::string range = "integer in [" + showNumber(min) + ", " + showNumber(max) + "]";
    Row row{{key, fallback, range, unit, doc, ""}, nullptr, nullptr, nullptr};
    row.read = [=](Params& p, S& s) { std::invoke(get, s) = p.integer(key, fallback, min, max); };
    row.write = [=](const S& s, nlohmann::json& j) { j[key] = std::invoke(get, s); };
    rows_.push_back(std::move(row));
    return *this;
  }
  template <class Get>
  FieldTable& boolean(const std::string& key, Get get, bool fallback, const std::string& doc) {
    Row row{{key, fallback, "`true` or `false`", "", doc, ""}, nullptr, nullptr, nullptr};
    row.read = [=](Params& p, S& s) { std::invoke(get, s) = p.boolean(key, fallback); };
    row.write = [=](const S& s, nlohmann::json& j) { j[key] = std::invoke(get, s); };
    rows_.push_back(std::move(row));
    return *this;
  }
  // Any string.
  template <class Get>
  FieldTable& text(const std::string& key, Get get, Default<S, std::string> fallback,
                   const std::string& doc) {
    Row row{doc_(key, fallback, "", "", doc), nullptr, nullptr, nullptr};
    row.read = [=](Params& p, S& s) { std::invoke(get, s) = p.string(key, fallback.at(s)); };
    row.write = [=](const S& s, nlohmann::json& j) { j[key] = std::invoke(get, s); };
    rows_.push_back(std::move(row));
    return *this;
  }
  // A string naming one of options, held as its value E.
  template <class Get, class E>
  FieldTable& choice(const std::string& key, Get get, E fallback,
                     std::vector<std::pair<std::string, E>> options, const std::string& doc) {
    std::vector<std::string> names;
    for (const auto& option : options) names.push_back(option.first);
    const auto nameOf = [options](E v) {
      for (const auto& [name, value] : options)
        if (value == v) return name;
      throw std::logic_error("a choice's value has no name");
    };
    Row row{{key, nameOf(fallback), describeChoice(names), "", doc, ""}, nullptr, nullptr,
            nullptr};
    row.read = [=](Params& p, S& s) {
      const std::string name = p.string(key, nameOf(fallback));
      for (const auto& [n, value] : options)
        if (n == name) {
          std::invoke(get, s) = value;
          return;
        }
      throw std::invalid_argument(choiceError(p.keyPath(key), names, name));
    };
    row.write = [=](const S& s, nlohmann::json& j) { j[key] = nameOf(std::invoke(get, s)); };
    rows_.push_back(std::move(row));
    return *this;
  }
  // A key whose reading is its own (a path, a registry's name, a list): doc
  // as the docs show it, read and write as the other rows' (write may be
  // empty: the key is not echoed).
  FieldTable& custom(FieldDoc doc, Read read, Write write) {
    rows_.push_back({std::move(doc), std::move(read), std::move(write), nullptr});
    return *this;
  }
  // A list whose entries each hold entry's keys (documented as key[i].<key>):
  // read and write are the list's own.
  template <class E>
  FieldTable& list(FieldDoc doc, const FieldTable<E>& entry, Read read, Write write) {
    custom(std::move(doc), std::move(read), std::move(write));
    rows_.back().entries = entry.docs();
    rows_.back().entry_prefix = "[i].";
    return *this;
  }
  // An object whose keys are keys's rows (documented as key.<key>) but whose
  // reading is its own.
  FieldTable& object(FieldDoc doc, const FieldTable& keys, Read read, Write write) {
    custom(std::move(doc), std::move(read), std::move(write));
    rows_.back().entries = keys.docs();
    rows_.back().entry_prefix = ".";
    return *this;
  }
  // An object read by its own table, every key its: after runs on the
  // section's Params before its finish (the checks and edits that need every
  // key of the section). The docs show sub's rows as key.<key>.
  FieldTable& section(const std::string& key, FieldTable sub,
                      std::function<void(Params&, S&)> after = {}) {
    auto table = std::make_shared<const FieldTable>(std::move(sub));
    Row row{{key, nullptr, "", "", "", ""}, nullptr, nullptr, nullptr};
    row.read = [=](Params& p, S& s) {
      Params o = p.object(key);
      table->read(o, s);
      if (after) after(o, s);
      o.finish();
    };
    row.write = [=](const S& s, nlohmann::json& j) { table->write(s, j[key]); };
    row.section = table;
    rows_.push_back(std::move(row));
    return *this;
  }

  // Every row's key from p (its default when absent) into s, in the rows'
  // order. Unknown keys are the caller's (p.finish()): an augmented solver
  // hands them on to its inner solver.
  void read(Params& p, S& s) const {
    for (const Row& row : rows_) row.read(p, s);
  }
  // read() into a struct of the defaults.
  S read(Params& p) const {
    S s{};
    read(p, s);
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
    for (const Row& row : rows_)
      if (row.write) row.write(s, j);
  }
  nlohmann::json write(const S& s) const {
    nlohmann::json j = nlohmann::json::object();
    write(s, j);
    return j;
  }
  // Every key's doc, a section's keys and a list's entries' under their
  // path ("plant.seed", "disturbance.pushes[i].start_s").
  std::vector<FieldDoc> docs() const {
    std::vector<FieldDoc> docs;
    for (const Row& row : rows_) {
      if (!row.section) docs.push_back(row.doc);
      const std::string prefix = row.doc.key + (row.section ? "." : row.entry_prefix);
      for (FieldDoc d : row.section ? row.section->docs() : row.entries) {
        d.key = prefix + d.key;
        docs.push_back(std::move(d));
      }
    }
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
    Read read;
    Write write;
    std::function<double(const S&)> value;  // a number row's, for the bounds that name it
    std::shared_ptr<const FieldTable> section = nullptr;
    std::vector<FieldDoc> entries = {};  // a list's or an object's keys
    std::string entry_prefix = {};
  };
  template <class T>
  static FieldDoc doc_(const std::string& key, const Default<S, T>& fallback,
                       const std::string& range, const std::string& unit,
                       const std::string& doc) {
    return {key, fallback.of ? nlohmann::json() : nlohmann::json(fallback.value), range, unit,
            doc, fallback.text};
  }
  std::function<double(const S&)> boundOf(const std::string& key) const {
    if (key.empty()) return nullptr;
    for (const Row& row : rows_)
      if (row.doc.key == key && row.value) return row.value;
    throw std::logic_error("a bound names '" + key + "', which is no earlier number row");
  }
  std::vector<Row> rows_;
};

}  // namespace mpc
