// configs/README.md's generated blocks: the text between
// <!-- NAME:begin --> and <!-- NAME:end -->, which a generator prints.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace mpc::test {

inline std::string beginMarker(const std::string& name) { return "<!-- " + name + ":begin -->\n"; }
inline std::string endMarker(const std::string& name) { return "<!-- " + name + ":end -->"; }

// The text between NAME's markers; "" when they are missing.
inline std::string betweenMarkers(const std::string& text, const std::string& name) {
  const std::string b = beginMarker(name);
  const size_t begin = text.find(b), end = text.find(endMarker(name));
  if (begin == std::string::npos || end == std::string::npos || end < begin) return "";
  return text.substr(begin + b.size(), end - begin - b.size());
}

inline std::string configsReadme() {
  std::ifstream in(std::string(MPC_SOURCE_DIR) + "/configs/README.md");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace mpc::test
