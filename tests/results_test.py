#!/usr/bin/python3
"""Tests of the orchestration package's shared pieces (harness/orchestration/): result files'
kind and schema, their atomic writes, the reproduce job list's sweep lines, and that the
Python side keeps no lists of solver, term or family names (MPCBENCH, when set, names the
binary whose `list --json` they are checked against)."""
import ast
import glob
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, ROOT)
from harness.orchestration import jobs, results  # noqa: E402

ORCHESTRATION = os.path.join(ROOT, "harness", "orchestration")


class KindAndSchema(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp()
        self.addCleanup(lambda: subprocess.run(["rm", "-rf", self.dir]))

    def path(self, name, doc):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            f.write(doc if isinstance(doc, str) else json.dumps(doc))
        return path

    def test_a_written_result_reads_back_with_its_kind_and_schema_first(self):
        path = os.path.join(self.dir, "sub", "t.json")
        results.write(path, {"rows": [1]}, "sweep")
        with open(path) as f:
            self.assertEqual(list(json.load(f)), ["kind", "schema", "rows"])
        self.assertEqual(results.read(path, "sweep"), {"kind": "sweep", "schema": 1, "rows": [1]})
        self.assertEqual(os.listdir(os.path.dirname(path)), ["t.json"])  # no temporary left

    def test_wrong_missing_or_old_headers_are_one_line_naming_the_file_and_key(self):
        cases = [({"kind": "solve", "schema": 1}, 'kind: is "solve", expected "run"'),
                 ({"schema": 1, "solver": "agd"}, 'kind: missing (expected "run"'),
                 ({"kind": "run", "schema": 2}, "schema: is 2, this code reads 1"),
                 ({"kind": "run"}, "schema: is null"),
                 ({"kind": "run", "schema": True}, "schema: is true"),
                 ([1], "not a result file (not a JSON object)"),
                 ("{", "not valid JSON")]
        for doc, message in cases:
            path = self.path("bad.json", doc)
            with self.assertRaises(results.ResultError) as e:
                results.read(path, "run")
            self.assertTrue(str(e.exception).startswith(f"{path}: {message}"), str(e.exception))
            self.assertNotIn("\n", str(e.exception))
        with self.assertRaises(results.ResultError) as e:
            results.read(os.path.join(self.dir, "none.json"), "run")
        self.assertIn("cannot be read", str(e.exception))

    def test_a_reader_may_take_either_of_two_kinds_and_the_document_says_which(self):
        run = self.path("r.json", {"kind": "run", "schema": 1})
        solve = self.path("s.json", {"kind": "solve", "schema": 1})
        soak = self.path("k.json", {"kind": "soak", "schema": 1})
        self.assertEqual(results.read(run, ("run", "solve"))["kind"], "run")
        self.assertEqual(results.read(solve, ("run", "solve"))["kind"], "solve")
        with self.assertRaises(results.ResultError) as e:
            results.read(soak, ("run", "solve"))
        self.assertIn('expected "run" or "solve"', str(e.exception))
        with self.assertRaises(ValueError):
            results.read(run, "metrics")

    def test_roles_pick_names_whatever_they_are(self):
        solvers = [{"name": "x", "roles": ["reference"]}, {"name": "y", "roles": []}]
        self.assertEqual(results.with_role(solvers, "reference"), ["x"])
        self.assertEqual(results.with_role({"a": ["handles_constraints"], "b": []},
                                           "handles_constraints"), ["a"])


class ReproduceJobs(unittest.TestCase):
    def test_the_job_list_expands_its_sweep_lines_in_place(self):
        lines = jobs.expand(os.path.join(ROOT, "configs", "reproduce.jobs"))
        self.assertEqual(len(lines), 82)
        self.assertTrue(all(line.startswith("{mpcbench} ") for line in lines))
        outs = [line.rsplit("--out ", 1)[1] for line in lines]
        self.assertEqual(len(set(outs)), len(outs))
        robots = [o for o in outs if o.startswith("{out}/robots-")]
        self.assertEqual(len(robots), 40)
        self.assertIn("{out}/robots-panda-trajectory-agd-equal.json", robots)
        # In the file's place: after the ADAM epsilon run, before the paper budgets.
        first = outs.index(robots[0])
        self.assertEqual(outs[first - 1], "{out}/circle-agd-eps0.json")
        self.assertEqual(outs[first + 40], "{out}/disturbance-agd.json")

    def test_a_bad_line_or_sweep_is_one_line_naming_the_file_and_line(self):
        with tempfile.TemporaryDirectory() as d:
            cases = [("# a comment\nsweep configs/sweeps/none.json\n",
                      ":2: configs/sweeps/none.json: cannot be read"),
                     ("sweep a b\n", ":1: expected `sweep FILE.json`"),
                     ("mpcbench run x\n", ":1: a job line starts with {mpcbench} or `sweep`")]
            for text, message in cases:
                path = os.path.join(d, "jobs")
                with open(path, "w") as f:
                    f.write(text)
                r = subprocess.run([sys.executable, ORCHESTRATION, "jobs", path],
                                   capture_output=True, text=True)
                self.assertEqual(r.returncode, 2)
                self.assertEqual(r.stdout, "")
                self.assertTrue(r.stderr.startswith(f"jobs: {path}{message}"), r.stderr)
                self.assertEqual(r.stderr.count("\n"), 1, r.stderr)


def string_literals(path):
    """The string constants of a Python file with their line numbers (docstrings aside)."""
    with open(path) as f:
        tree = ast.parse(f.read(), path)
    docstrings = {id(n.body[0].value) for n in ast.walk(tree)
                  if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef)) and n.body
                  and isinstance(n.body[0], ast.Expr) and isinstance(n.body[0].value, ast.Constant)}
    return [(n.value, n.lineno) for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str)
            and id(n) not in docstrings]


@unittest.skipUnless(os.environ.get("MPCBENCH"), "MPCBENCH names no mpcbench binary")
class NamesComeFromMpcbench(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.listing = results.catalogue(os.environ["MPCBENCH"])

    def test_mpcbench_and_the_readers_agree_on_kinds_and_schemas(self):
        for kind, schema in self.listing["result_kinds"].items():
            self.assertEqual(results.SCHEMAS.get(kind), schema, kind)

    def test_the_list_names_one_reference_by_its_role(self):
        self.assertEqual(len(results.with_role(self.listing["solvers"], "reference")), 1)
        self.assertTrue(results.with_role(self.listing["solvers"], "handles_constraints"))

    def test_the_readme_tables_check_passes_here_and_fails_on_a_stale_copy(self):
        """harness/orchestration readme: the committed README holds mpcbench's tables; a copy
        with a changed default is stale until written, and then equals the committed one."""
        readme = os.path.join(ROOT, "configs", "README.md")
        command = [sys.executable, ORCHESTRATION, "readme", "--mpcbench", os.environ["MPCBENCH"]]
        self.assertEqual(subprocess.run(command + ["--check", readme]).returncode, 0)
        with tempfile.TemporaryDirectory() as d:
            copy = os.path.join(d, "README.md")
            with open(readme) as f:
                text = f.read()
            stale = text.replace("| `plant.seed` | `0` |", "| `plant.seed` | `1` |")
            self.assertNotEqual(stale, text)
            with open(copy, "w") as f:
                f.write(stale)
            check = subprocess.run(command + ["--check", copy], capture_output=True, text=True)
            self.assertEqual(check.returncode, 1)
            self.assertIn("the config-keys block differs", check.stderr)
            self.assertEqual(subprocess.run(command + [copy], capture_output=True).returncode, 0)
            with open(copy) as f:
                self.assertEqual(f.read(), text)
            # A block mpcbench has no table for is bad input, named.
            with open(copy, "w") as f:
                f.write(text.replace("<!-- cost-terms:", "<!-- cost-term:"))
            unknown = subprocess.run(command + [copy], capture_output=True, text=True)
            self.assertEqual(unknown.returncode, 2)
            self.assertIn("no table 'cost-term'", unknown.stderr)

    # A figure of one constraint family reads that family's own fields (a plane's normal,
    # a joint's limits) and so names it; no file keeps a list of them.
    FAMILY_FIGURES = {"constraints.py": {"torque"},
                      "constraints_paths.py": {"ee_half_spaces", "joint_position"}}

    def test_no_python_file_names_a_solver_term_or_family_in_its_code(self):
        """The orchestration package and the figures hold no solver, cost term or constraint
        family name as a string; the exceptions are common.PAPER_SOLVERS, the two solvers
        the paper compares (REPORT.md's claims are about them), and FAMILY_FIGURES."""
        # A term by the name the result files give it (a type, ee_position, is also a
        # figure's name).
        names = ({s["name"] for s in self.listing["solvers"]}
                 | {t["default_name"] for t in self.listing["cost_terms"]}
                 | set(self.listing["constraint_families"]))
        self.assertIn("ipopt", names)  # the scan has something to find
        found = []
        for path in sorted(glob.glob(os.path.join(ROOT, "plots", "*.py")) +
                           glob.glob(os.path.join(ORCHESTRATION, "*.py"))):
            with open(path) as f:
                lines = f.read().split("\n")
            allowed = self.FAMILY_FIGURES.get(os.path.basename(path), set())
            for value, line in string_literals(path):
                if (value in names and value not in allowed
                        and not lines[line - 1].startswith("PAPER_SOLVERS = ")):
                    found.append(f"{os.path.relpath(path, ROOT)}:{line}: {value!r}")
        self.assertEqual(found, [])


if __name__ == "__main__":
    unittest.main()
