#!/usr/bin/python3
"""Tests of harness/orchestration/tune.py: the selection rule, the errors of bad tuning files,
and a tiny tuning end to end, twice, with equal choices and numbers (MPCBENCH names the
binary)."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "tests"))
from bad_files import check_bad_files  # noqa: E402
from harness.orchestration import results, tune  # noqa: E402

TUNE = [os.path.join(ROOT, "harness", "orchestration"), "tune"]
TINY = {"base": "configs/circle.json",
        "set": ["duration_s=0.2", "solver.warmup_iterations=500", "plant.q_noise_std=0.0003",
                "plant.v_noise_std=0.003"],
        "seeds": [1, 2],
        "solvers": {"agd": {"set": ["solver.budget.iterations=2"],
                            "grid": {"solver.params.alpha": [0.05, 0.2]}}},
        "held_out": {"set": ["duration_s=0.2", "solver.warmup_iterations=500"], "seeds": [3],
                     "scenarios": {"omega-3": ["task.omega_rad_s=3"]}}}


def row(alpha, seed, status, cost):
    return {"solver.params.alpha": alpha, "plant.seed": seed, "status": status,
            "running_cost.mean": cost, "tracking_error_mm.rms": 1.0}


class Rule(unittest.TestCase):
    grid = {"solver.params.alpha": [0.1, 0.2, 0.3]}

    def test_the_lowest_mean_cost_without_a_diverged_seed_wins(self):
        rows = [row(0.1, 1, "ok", 3.0), row(0.1, 2, "ok", 3.0),
                row(0.2, 1, "ok", 1.0), row(0.2, 2, "diverged", 0.5),  # cheapest, but diverged
                row(0.3, 1, "ok", 2.0), row(0.3, 2, "ok", 2.5)]
        points, best = tune.choose(self.grid, rows)
        self.assertEqual(best, 2)
        self.assertEqual(points[best]["values"], {"solver.params.alpha": 0.3})
        self.assertEqual(points[best]["mean_running_cost"], 2.25)
        self.assertFalse(points[1]["stable"])

    def test_a_tie_goes_to_the_first_point_and_no_stable_point_chooses_none(self):
        rows = [row(0.1, 1, "ok", 2.0), row(0.2, 1, "ok", 2.0)]
        self.assertEqual(tune.choose(self.grid, rows)[1], 0)
        self.assertIsNone(tune.choose(self.grid, [row(0.1, 1, "diverged", None)])[1])

    def test_a_choice_is_a_nested_config_fragment(self):
        self.assertEqual(tune.nested({"solver.name": "gd", "solver.params.alpha": 0.001,
                                      "solver.budget.iterations": 8}),
                         {"solver": {"name": "gd", "params": {"alpha": 0.001},
                                     "budget": {"iterations": 8}}})


DELETE = object()


def changed(path, value):
    """TINY with the key at path (a list of keys) set to value, or deleted."""
    doc = json.loads(json.dumps(TINY))
    node = doc
    for key in path[:-1]:
        node = node[key]
    if value is DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return doc


class BadFiles(unittest.TestCase):
    cases = [
        (changed(["seed"], [1]), "seed: unknown key"),
        (changed(["seeds"], []), "seeds: must be a non-empty array"),
        (changed(["seeds"], [1, 1]), "seeds: has a seed twice"),
        (changed(["solvers"], {}), "solvers: must be a non-empty object"),
        (changed(["solvers", "agd"], {"grid": {"solver.params.alpha": [1]}, "sets": []}),
         "solvers.agd.sets: unknown key"),
        (changed(["solvers", "agd"], {"grid": {"alpha": [1]}}),
         "solvers.agd.grid.alpha: must be a solver.params.* key path"),
        (changed(["solvers", "agd"], {"grid": {"solver.params.alpha": []}}),
         "solvers.agd.grid.solver.params.alpha: must be a non-empty array"),
        (changed(["solvers", "agd"], {"set": ["duration_s=1"],
                                      "grid": {"solver.params.alpha": [1]}}),
         "solvers.agd.set[0]: must set a solver.* key"),
        (changed(["solvers", "agd"], {"grid": {"solver.params.alpha": [None]}}),
         "solvers.agd: axes.solver.params.alpha[0]: must be a number"),
        (changed(["base"], "configs/none.json"),
         "solvers.agd: base: configs/none.json: no such file"),
        (changed(["held_out", "scenarios"], {}),
         "held_out.scenarios: must be a non-empty object"),
        (changed(["held_out", "scenarios"], {"a b": []}),
         "held_out.scenarios.a b: must be a name"),
        (changed(["held_out", "scenarios"], {"w": ["task.omega_rad_s"]}),
         "held_out.scenarios.w[0]: must be a \"key.path=value\""),
        (changed(["held_out", "seeds"], DELETE), "held_out.seeds: must be a non-empty array"),
    ]

    def test_each_bad_file_is_one_line_naming_the_key_exit_two_and_writes_nothing(self):
        check_bad_files(self, TUNE, "tune", self.cases + [("[", "malformed JSON")])

    def test_the_committed_tuning_file_is_valid(self):
        with open(os.path.join(ROOT, "configs", "tuning.json")) as f:
            tune.check(json.load(f))


@unittest.skipUnless(os.environ.get("MPCBENCH"), "MPCBENCH names no mpcbench binary")
class TinyTuning(unittest.TestCase):
    def run_tuning(self, tmp, name):
        path = os.path.join(tmp, "tiny.json")
        with open(path, "w") as f:
            json.dump(TINY, f)
        out = os.path.join(tmp, name)
        r = subprocess.run([sys.executable, *TUNE, path, "--mpcbench", os.environ["MPCBENCH"],
                            "--out", out], capture_output=True, text=True, cwd=tmp)
        self.assertEqual(r.returncode, 0, r.stderr + r.stdout)
        result = results.read(os.path.join(out, "tuning.json"), "tuning")
        with open(os.path.join(out, "tuned", "agd.json")) as f:
            return result, json.load(f)

    def test_a_tiny_tuning_chooses_by_the_rule_and_twice_gives_equal_choices_and_numbers(self):
        tmp = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, tmp)
        first, tuned = self.run_tuning(tmp, "first")
        agd = first["solvers"]["agd"]
        self.assertEqual(len(agd["points"]), 2)
        self.assertEqual([len(p["seeds"]) for p in agd["points"]], [2, 2])
        costs = [p["mean_running_cost"] for p in agd["points"]]
        self.assertNotEqual(costs[0], costs[1])
        self.assertEqual(agd["chosen"], costs.index(min(costs)))
        self.assertEqual(tuned, {"solver": {"name": "agd", "budget": {"iterations": 2},
                                            "params": {"alpha": [0.05, 0.2][agd["chosen"]]}}})
        held = first["held_out"]["omega-3"]
        self.assertEqual(sorted(r["setting"] for r in held), ["default", "tuned"])
        self.assertTrue(all(r["status"] == "ok" and r["running_cost"] > 0 for r in held))

        second, tuned_again = self.run_tuning(tmp, "second")
        self.assertEqual(second["solvers"], first["solvers"])
        self.assertEqual(second["held_out"], first["held_out"])
        self.assertEqual(tuned_again, tuned)


if __name__ == "__main__":
    unittest.main()
