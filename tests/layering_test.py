#!/usr/bin/python3
"""The suite's rooms depend only downward: problems <- solvers <- harness/loop <- harness/app
(and harness/bench, a second application), as CMakeLists.txt's libraries link; the figures
(plots/) read result files, so of the harness they import only its result reader
(harness/orchestration/results.py), which imports nothing of the suite. Checked over the
sources' quoted #includes and the Python imports, and, so that the check can fail, over a
scratch tree that breaks each rule."""
import ast
import os
import re
import sys
import tempfile
import unittest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

# Each C++ room and the rooms it may include from, itself among them.
CXX_ROOMS = {
    "problems": {"problems"},
    "solvers": {"solvers", "problems"},
    "harness/loop": {"harness/loop", "solvers", "problems"},
    "harness/app": {"harness/app", "harness/loop", "solvers", "problems"},
    "harness/bench": {"harness/bench", "harness/app", "harness/loop", "solvers", "problems"},
}
# Quoted includes that name no room, with why they may.
NOT_A_ROOM = {"git_state.h": "generated into the build tree by cmake/git_state.cmake"}
# The suite's modules the figures may import (besides plots/' own).
PLOTS_MAY_IMPORT = {"harness.orchestration.results"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def room_of(path, rooms):
    """The longest room prefix of a repository-relative path, or None."""
    best = None
    for room in rooms:
        if path == room or path.startswith(room + "/"):
            best = room if best is None or len(room) > len(best) else best
    return best


def sources(root, room, suffixes):
    for folder, _, names in os.walk(os.path.join(root, room)):
        for name in sorted(names):
            if name.endswith(suffixes):
                yield os.path.join(folder, name)


def cxx_violations(root):
    """One line per include that points up or sideways, or names no room."""
    found = []
    for room in CXX_ROOMS:
        for path in sources(root, room, (".h", ".cpp")):
            rel = os.path.relpath(path, root)
            if room_of(rel, CXX_ROOMS) != room:
                continue  # a deeper room's file, checked as that room's
            with open(path) as f:
                text = f.read()
            for target in INCLUDE.findall(text):
                if target in NOT_A_ROOM:
                    continue
                to = room_of(target, CXX_ROOMS)
                if to is None:
                    found.append(f"{rel}: includes \"{target}\", which is in no room")
                elif to not in CXX_ROOMS[room]:
                    found.append(f"{rel}: includes \"{target}\": {room} may not depend on {to}")
    return found


def imports(path):
    with open(path) as f:
        tree = ast.parse(f.read(), path)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module
            for alias in node.names:
                yield f"{node.module}.{alias.name}"


def python_violations(root):
    found = []
    for path in sources(root, "plots", (".py",)):
        rel = os.path.relpath(path, root)
        for name in imports(path):
            suite = name.split(".")[0] in ("harness", "solvers", "problems", "tests")
            allowed = any(name == m or m.startswith(name + ".") or name.startswith(m + ".")
                          for m in PLOTS_MAY_IMPORT)
            if suite and not allowed:
                found.append(f"{rel}: imports {name}: the figures read only result files")
    reader = os.path.join(root, "harness", "orchestration", "results.py")
    if os.path.exists(reader):
        for name in imports(reader):
            if name.split(".")[0] in ("harness", "plots", "solvers", "problems", "tests"):
                found.append(f"harness/orchestration/results.py: imports {name}")
    return found


def violations(root):
    return cxx_violations(root) + python_violations(root)


class Layering(unittest.TestCase):
    def test_the_tree_depends_only_downward(self):
        self.assertEqual(violations(ROOT), [])

    def test_every_room_exists(self):
        for room in list(CXX_ROOMS) + ["plots", "harness/orchestration"]:
            self.assertTrue(os.path.isdir(os.path.join(ROOT, room)), room)

    def test_a_tree_that_breaks_each_rule_fails(self):
        bad = {
            "problems/a.h": '#include "solvers/b.h"\n',
            "solvers/b.h": '#include "harness/loop/c.h"\n',
            "harness/loop/c.h": '#include "harness/app/d.h"\n#include "git_state.h"\n',
            "harness/app/d.h": '#include "harness/bench/e.h"\n#include "tests/support.h"\n',
            "harness/bench/e.h": '#include "harness/app/d.h"\n',
            "plots/f.py": "from harness.orchestration import sweep\nimport harness.orchestration.results\n",
            "harness/orchestration/results.py": "import plots.common\n",
        }
        with tempfile.TemporaryDirectory() as root:
            for rel, text in bad.items():
                os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
                with open(os.path.join(root, rel), "w") as f:
                    f.write(text)
            found = violations(root)
        self.assertEqual(found, [
            'problems/a.h: includes "solvers/b.h": problems may not depend on solvers',
            'solvers/b.h: includes "harness/loop/c.h": solvers may not depend on harness/loop',
            'harness/loop/c.h: includes "harness/app/d.h": harness/loop may not depend on '
            'harness/app',
            'harness/app/d.h: includes "harness/bench/e.h": harness/app may not depend on '
            'harness/bench',
            'harness/app/d.h: includes "tests/support.h", which is in no room',
            "plots/f.py: imports harness.orchestration.sweep: the figures read only result files",
            "harness/orchestration/results.py: imports plots.common",
        ])


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1] + sys.argv[1:])
