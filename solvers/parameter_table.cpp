#include "solvers/parameter_table.h"

#include <vector>

#include "solvers/registry.h"

namespace mpc {

namespace {
std::string row(const std::string& solver, const FieldDoc& f) {
  return markdownRow({solver, "`" + f.key + "`", defaultCell(f), f.range, f.unit, f.doc + "."});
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
      table += markdownRow({solver, "", "", "", "", whose + (changed.empty() ? "." : ", but:")});
      solver.clear();
      for (const FieldDoc& f : changed) table += row("", f);
    }
  }
  return table;
}

}  // namespace mpc
