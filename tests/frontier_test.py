#!/usr/bin/python3
"""The frontier study end to end on a tiny grid (MPCBENCH names the binary): a tuning, Ipopt's
reference, an iterations sweep with a cut and a rate sweep, then plots/frontier.py's figures
and tables from them alone."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, os.path.join(ROOT, "tests"))
from tune_test import TINY  # noqa: E402

SHORT = ["duration_s=0.2", "solver.warmup_iterations=500"]
SWEEPS = {
    "reference": {"base": "configs/circle.json",
                  "set": SHORT + ["solver.name=ipopt", "solver.budget.iterations=100",
                                  "solver.budget.tolerance=1e-8"],
                  "axes": {"reference": [{"scenario": "circle"}]},
                  "columns": ["config.duration_s"]},
    # The cut on a deterministic metric: 2 iterations are above 1.5, so 3 are not run.
    "solvers": {"base": "configs/circle.json", "set": SHORT,
                "axes": {"scenario": ["circle"],
                         "setting": [{"solver.name": "agd"}, {"solver.name": "ddp"}],
                         "solver.budget.iterations": [1, 2, 3]},
                "cut": {"axis": "solver.budget.iterations",
                        "metric": "iterations_per_cycle.mean", "above": 1.5},
                "columns": ["config.duration_s", "iterations_per_cycle.mean"]},
    "rate": {"base": "configs/circle.json", "set": SHORT + ["solver.budget.mode=wall_clock"],
             "axes": {"setting": [{"solver.name": "agd"}],
                      "rate": [{"plant.timestep_s": 0.001, "solver.budget.wall_us": 1000},
                               {"plant.timestep_s": 0.0005, "solver.budget.wall_us": 500}]},
             "cut": {"axis": "rate", "metric": "deadline_misses", "per": "cycles",
                     "above": 0.001},
             "columns": ["cycles", "config.duration_s", "iterations_per_cycle.mean"]},
}


@unittest.skipUnless(os.environ.get("MPCBENCH"), "MPCBENCH names no mpcbench binary")
class TinyFrontier(unittest.TestCase):
    def python(self, *args):
        r = subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=ROOT)
        self.assertEqual(r.returncode, 0, r.stderr + r.stdout)
        return r

    def test_the_study_runs_on_a_tiny_grid_and_the_report_reads_its_tables(self):
        tmp = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, tmp)
        study, mpcbench = os.path.join(tmp, "frontier"), os.environ["MPCBENCH"]
        tiny = os.path.join(tmp, "tuning.json")
        with open(tiny, "w") as f:
            json.dump(TINY, f)
        self.python("harness/orchestration", "tune", tiny, "--mpcbench", mpcbench, "--out",
                    os.path.join(study, "tune"))
        for name, doc in SWEEPS.items():
            path = os.path.join(tmp, f"{name}.json")
            with open(path, "w") as f:
                json.dump(doc, f)
            self.python("harness/orchestration", "sweep", path, "--mpcbench", mpcbench, "--out",
                        os.path.join(study, name))

        with open(os.path.join(study, "solvers", "sweep.json")) as f:
            table = json.load(f)
        self.assertEqual([r["status"] for r in table["rows"]], ["ok", "ok", "cut"] * 2)
        self.assertEqual(sorted(os.listdir(os.path.join(study, "solvers", "runs"))),
                         sorted(f"scenario-circle_setting-{s}_iterations-{k}.{ext}"
                                for s in ("agd", "ddp") for k in (1, 2)
                                for ext in ("json", "csv", "log", "stamp")))
        self.assertEqual(len(table["load_average"]["start"]), 3)

        figures = os.path.join(tmp, "figures")
        self.python("plots/frontier.py", study, "--out", figures)
        for stem in ("frontier_circle", "frontier_rate"):
            self.assertTrue(os.path.exists(os.path.join(figures, f"{stem}.png")), stem)
        with open(os.path.join(study, "FRONTIER.md")) as f:
            text = f.read()
        for expected in ("### Frontier: `circle`", "| agd | ", "| 3 it |", "cut",
                         "### Fair tuning", "| omega-3 | agd |", "### Highest control rate",
                         "load average (1, 5, 15 min)", "![frontier: circle](../figures/"):
            self.assertIn(expected, text)


if __name__ == "__main__":
    unittest.main()
