#include "solvers/parameter_table.h"

#include <vector>

#include "solvers/registry.h"

namespace mpc {

namespace {
// A markdown table's cell: a | inside it would end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string line(const std::vector<std::string>& cells) {
  std::string text = "|";
  for (const std::string& c : cells) text += c.empty() ? " |" : " " + cell(c) + " |";
  return text + "\n";
}

std::string row(const std::string& solver, const FieldDoc& f) {
  return line({solver, "`" + f.key + "`", "`" + showValue(f.default_value) + "`", f.range, f.unit,
               f.doc + "."});
}

const FieldDoc* find(const std::vector<FieldDoc>& fields, const std::string& key) {
  for (const FieldDoc& f : fields)
    if (f.key == key) return &f;
  return nullptr;
}
}  // namespace

std::string solverParameterTable() {
  std::string table =
      "| solver | key | default | range | unit | meaning |\n"
      "|---|---|---|---|---|---|\n";
  struct Shown {
    std::string solver;  // the first solver shown with it
    ParameterPart part;
  };
  std::vector<Shown> shown;
  for (const std::string& name : solverNames()) {
    std::string solver = "`" + name + "`";  // in its first row only
    for (const ParameterPart& part : makeSolver(name)->parameterDocs()) {
      const Shown* earlier = nullptr;
      for (const Shown& s : shown)
        if (s.part.owner == part.owner) earlier = &s;
      if (!earlier) {
        for (const FieldDoc& f : part.fields) {
          table += row(solver, f);
          solver.clear();
        }
        shown.push_back({name, part});
        continue;
      }
      std::vector<FieldDoc> changed;
      for (const FieldDoc& f : part.fields) {
        const FieldDoc* before = find(earlier->part.fields, f.key);
        if (!before || *before != f) changed.push_back(f);
      }
      const std::string whose = earlier->solver == part.owner
                                    ? "`" + part.owner + "`'s keys"
                                    : "the " + part.owner + "'s keys as for `" +
                                          earlier->solver + "`";
      table += line({solver, "", "", "", "", whose + (changed.empty() ? "." : ", but:")});
      solver.clear();
      for (const FieldDoc& f : changed) table += row("", f);
    }
  }
  return table;
}

}  // namespace mpc
