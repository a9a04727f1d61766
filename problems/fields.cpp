#include "problems/fields.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mpc {

namespace {
// The fewest significant digits in C's format ('g' or 'e') that read back as v.
std::string shortest(double v, char format) {
  char text[40];
  for (int digits = 0; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, format == 'g' ? "%.*g" : "%.*e", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  // C's exponent "1e-08", "1e+09" as one writes it: "1e-8", "1e9".
  std::string s = text;
  const size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string exponent = s.substr(e + 1);
  const bool negative = exponent[0] == '-';
  exponent.erase(0, exponent.find_first_not_of("+-0"));
  return s.substr(0, e + 1) + (negative ? "-" : "") + (exponent.empty() ? "0" : exponent);
}
}  // namespace

std::string showNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == std::floor(v) && std::fabs(v) < 1e6) return std::to_string(static_cast<long>(v));
  const std::string plain = shortest(v, 'g'), scientific = shortest(v, 'e');
  return scientific.size() < plain.size() ? scientific : plain;
}

std::string showValue(const nlohmann::json& v) {
  if (v.is_number()) return showNumber(v.get<double>());
  return v.dump();
}

std::string describeRange(const Range& r) {
  const auto bound = [](const std::string& key, double value) {
    return key.empty() ? showNumber(value) : "`" + key + "`";
  };
  std::string text;
  if (r.max_key.empty() && std::isinf(r.max))
    text = (r.open_min ? "> " : ">= ") + bound(r.min_key, r.min);
  else
    text = (r.open_min ? "(" : "[") + bound(r.min_key, r.min) + ", " + bound(r.max_key, r.max) +
           (r.open_max ? ")" : "]");
  if (!r.min_key.empty() || !r.max_key.empty()) text += ", the default lifted into it";
  if (!r.not_below_key.empty()) text += ", >= `" + r.not_below_key + "`";
  return text;
}

namespace {
std::string listed(const std::vector<std::string>& names, const std::string& open,
                   const std::string& close) {
  std::string text;
  for (size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + open + names[i] + close;
  return text;
}
}  // namespace

std::string markdownRow(const std::vector<std::string>& cells) {
  std::string text = "|";
  for (const std::string& c : cells) {
    if (c.empty()) {
      text += " |";
      continue;
    }
    text += " ";
    for (char ch : c) text += ch == '|' ? std::string("\\|") : std::string(1, ch);
    text += " |";
  }
  return text + "\n";
}

std::string defaultCell(const FieldDoc& f) {
  return f.default_text.empty() ? "`" + showValue(f.default_value) + "`" : f.default_text;
}

std::string describeChoice(const std::vector<std::string>& names) {
  return listed(names, "`\"", "\"`");
}

std::string choiceError(const std::string& key_path, const std::vector<std::string>& names,
                        const std::string& got) {
  return key_path + ": must be " + listed(names, "\"", "\"") + " (got \"" + got + "\")";
}

}  // namespace mpc
