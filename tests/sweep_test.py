#!/usr/bin/python3
"""Tests of harness/orchestration/sweep.py: the grid and zip expansions, the errors of bad sweep
files, and a tiny real sweep end to end (MPCBENCH names the binary)."""
import csv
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
from harness.orchestration import results, sweep  # noqa: E402

# The package's entry point, which runs from any directory.
SWEEP = [os.path.join(ROOT, "harness", "orchestration"), "sweep"]


def runs_of(doc):
    return sweep.expand(sweep.check(doc))


class Expansion(unittest.TestCase):
    def test_grid_is_every_combination_the_first_axis_slowest(self):
        runs = runs_of({"base": "configs/circle.json", "set": ["duration_s=1"],
                        "axes": {"plant.payload_kg": [0, 1.5],
                                 "solver.name": ["agd", "ddp", "gd"]}})
        self.assertEqual([r["values"] for r in runs],
                         [{"plant.payload_kg": p, "solver.name": s}
                          for p in (0, 1.5) for s in ("agd", "ddp", "gd")])
        self.assertEqual([r["name"] for r in runs][:2],
                         ["payload_kg-0_name-agd", "payload_kg-0_name-ddp"])
        self.assertEqual(runs[4]["line"],
                         "{mpcbench} run configs/circle.json --set duration_s=1 "
                         "--set plant.payload_kg=1.5 --set solver.name=ddp "
                         "--out {out}/payload_kg-1.5_name-ddp.json")

    def test_zip_pairs_the_ith_values_and_seeds_multiply_it(self):
        runs = runs_of({"base": "configs/circle.json", "mode": "zip", "seeds": [1, 2],
                        "axes": {"solver.name": ["agd", "ddp"],
                                 "solver.budget.iterations": [8, 2]}})
        self.assertEqual([r["values"] for r in runs],
                         [{"solver.name": "agd", "solver.budget.iterations": 8, "plant.seed": 1},
                          {"solver.name": "ddp", "solver.budget.iterations": 2, "plant.seed": 1},
                          {"solver.name": "agd", "solver.budget.iterations": 8, "plant.seed": 2},
                          {"solver.name": "ddp", "solver.budget.iterations": 2, "plant.seed": 2}])
        self.assertEqual(runs[3]["name"], "name-ddp_iterations-2_seed-2")
        self.assertIn("--set plant.seed=2 --out", runs[3]["line"])

    def test_values_reach_mpcbench_as_json_and_shell_quoted(self):
        runs = runs_of({"base": "configs/circle.json",
                        "axes": {"plant.payload_offset_m": [[0, 0, 0.1]], "label": ["1"],
                                 "solver.feedback": [True]}})
        self.assertIn("--set 'plant.payload_offset_m=[0,0,0.1]'", runs[0]["line"])
        self.assertIn("--set 'label=\"1\"'", runs[0]["line"])  # a string, not the number 1
        self.assertIn("--set solver.feedback=true", runs[0]["line"])

    def test_axes_sharing_a_last_key_are_named_by_their_paths(self):
        runs = runs_of({"base": "configs/circle.json",
                        "axes": {"solver.params.alpha": [0.1], "other.alpha": [1]}})
        self.assertEqual(runs[0]["name"], "solver_params_alpha-0.1_other_alpha-1")

    def test_a_bundle_axis_sets_its_keys_together(self):
        runs = runs_of({"base": "configs/circle.json", "axes": {
            "plant.payload_kg": [0, 2],
            "solver": [{"solver.name": "agd", "solver.budget.iterations": 8},
                       {"solver.name": "ddp", "solver.budget.iterations": 2}]}})
        self.assertEqual([r["name"] for r in runs],
                         ["payload_kg-0_solver-agd-8", "payload_kg-0_solver-ddp-2",
                          "payload_kg-2_solver-agd-8", "payload_kg-2_solver-ddp-2"])
        self.assertIn("--set plant.payload_kg=2 --set solver.name=ddp "
                      "--set solver.budget.iterations=2 --out", runs[3]["line"])

    def test_a_base_in_an_axis_value_is_the_runs_config_named_by_its_stem(self):
        runs = runs_of({"base": "configs/circle.json", "axes": {
            "setting": [{"base": "configs/disturbance.json", "solver.name": "ddp"},
                        {"solver.name": "agd"}]}})
        self.assertEqual([r["name"] for r in runs], ["setting-disturbance-ddp", "setting-agd"])
        self.assertEqual(runs[0]["line"], "{mpcbench} run configs/disturbance.json "
                         "--set solver.name=ddp --out {out}/setting-disturbance-ddp.json")
        self.assertTrue(runs[1]["line"].startswith("{mpcbench} run configs/circle.json "))

    def test_a_cut_groups_the_runs_that_differ_only_in_its_axis_in_the_axis_order(self):
        doc = sweep.check({"base": "configs/circle.json", "axes": {
            "solver.name": ["agd", "ddp"], "solver.budget.iterations": [1, 2, 4]},
            "seeds": [1, 2],
            "cut": {"axis": "solver.budget.iterations", "metric": "solve_time_us.p50",
                    "above": 1000}})
        runs = sweep.expand(doc)
        lines = sweep.lines_of(doc, runs)
        self.assertEqual(len(lines), 4)
        for line in lines:
            self.assertEqual([runs[i]["values"]["solver.budget.iterations"] for i in line],
                             [1, 2, 4])
            self.assertEqual(len({runs[i]["values"]["plant.seed"] for i in line}), 1)
        cut = doc["cut"]
        self.assertTrue(sweep.exceeds({"solve_time_us": {"p50": 1000.5}}, cut))
        self.assertFalse(sweep.exceeds({"solve_time_us": {"p50": 1000}}, cut))
        self.assertFalse(sweep.exceeds({"solve_time_us": {"p50": None}}, cut))
        per = {"metric": "deadline_misses", "per": "cycles", "above": 0.001}
        self.assertTrue(sweep.exceeds({"deadline_misses": 2, "cycles": 1000}, per))
        self.assertFalse(sweep.exceeds({"deadline_misses": 1, "cycles": 1000}, per))
        self.assertFalse(sweep.exceeds({"deadline_misses": 0, "cycles": 0}, per))

    def test_no_axes_is_the_base_alone(self):
        self.assertEqual([r["name"] for r in runs_of({"base": "configs/circle.json"})], ["circle"])

    def test_a_name_template_names_runs_by_the_bundles_names_which_set_nothing(self):
        runs = runs_of({"base": "configs/circle.json", "name": "x-{task}-{s}-seed{seed}",
                        "axes": {"s": [{"name": "fast", "solver.name": "agd"},
                                       {"solver.name": "ddp"}],
                                 "task": [{"name": "eight", "task.type": "figure_eight",
                                           "base": "configs/panda.json"}]},
                        "seeds": [3]})
        self.assertEqual([r["name"] for r in runs], ["x-eight-fast-seed3", "x-eight-ddp-seed3"])
        self.assertEqual(runs[0]["line"],
                         "{mpcbench} run configs/panda.json --set solver.name=agd "
                         "--set task.type=figure_eight --set plant.seed=3 "
                         "--out {out}/x-eight-fast-seed3.json")
        self.assertNotIn("name=", runs[1]["line"].replace("solver.name=", ""))


class Studies(unittest.TestCase):
    def test_every_committed_sweep_file_expands(self):
        sweeps = os.path.join(ROOT, "configs", "sweeps")
        counts = {f: len(sweep.load(os.path.join(sweeps, f)))
                  for f in sorted(os.listdir(sweeps)) if f.endswith(".json")}
        self.assertEqual(counts, {"delay.json": 24, "friction.json": 16, "mismatch.json": 16,
                                  "noise.json": 16, "payload.json": 20, "tiny.json": 2,
                                  "frontier-solvers.json": 110, "frontier-reference.json": 3,
                                  "frontier-rate.json": 20, "robots.json": 40})

    def test_the_robots_sweep_is_the_robots_runs_reproduce_always_had(self):
        runs = sweep.load(os.path.join(ROOT, "configs", "sweeps", "robots.json"))
        names = [r["name"] for r in runs]
        self.assertEqual(len(set(names)), 40)
        self.assertIn("robots-panda-trajectory-ddp-equal", names)
        self.assertIn("robots-ur5e-waypoints-agd", names)
        line = runs[names.index("robots-panda-trajectory-ddp")]["line"]
        for part in ("run configs/panda.json ", "--set task.type=trajectory",
                     "--set task.file=trajectories/panda_eight.csv",
                     "--set ocp.weights.ee_orientation=1", "--set solver.name=ddp",
                     "--set solver.budget.iterations=2", "--set duration_s=6",
                     "--set label=robots-tasks"):
            self.assertIn(part, line)
        self.assertNotIn("equal_compute", line)


class BadFiles(unittest.TestCase):
    cases = [
        ({"base": "configs/none.json"}, "base: configs/none.json: no such file"),
        ({}, "base: must be a config file's path"),
        ({"base": "configs/circle.json", "axis": {}}, "axis: unknown key"),
        ({"base": "configs/circle.json", "mode": "product"}, "mode: must be \"grid\" or \"zip\""),
        ({"base": "configs/circle.json", "axes": {"a": []}}, "axes.a: must be a non-empty array"),
        ({"base": "configs/circle.json", "axes": {"a": [None]}}, "axes.a[0]: must be a number"),
        ({"base": "configs/circle.json", "axes": {"a..b": [1]}}, "axes.a..b: must be a key path"),
        ({"base": "configs/circle.json", "mode": "zip", "axes": {"a": [1, 2], "b": [1]}},
         "axes.b: has 1 values; zip needs 2, as axes.a"),
        ({"base": "configs/circle.json", "set": ["duration_s"]},
         "set[0]: must be a \"key.path=value\""),
        ({"base": "configs/circle.json", "set": ["a=1"], "axes": {"a": [2]}},
         "axes.a: is also given in set[0]"),
        ({"base": "configs/circle.json", "seeds": [1, 1]}, "seeds: has a seed twice"),
        ({"base": "configs/circle.json", "axes": {"s": [{"solver.name": "agd"}, "ddp"]}},
         "axes.s[1]: must be a non-empty object"),
        ({"base": "configs/circle.json", "seeds": [1.5]}, "seeds[0]: must be an integer"),
        ({"base": "configs/circle.json", "axes": {"a": ["x y", "x_y"]}},
         "axes: runs 0 and 1 would both be named a-x_y"),
        ({"base": "configs/circle.json", "axes": {"s": [{"base": "configs/none.json"}]}},
         "axes.s[0].base: configs/none.json: no such file"),
        ({"base": "configs/circle.json", "axes": {"base": [3]}},
         "axes.base[0]: must be a config file's path"),
        ({"base": "configs/circle.json", "axes": {"a": [1]}, "cut": []},
         "cut: must be an object"),
        ({"base": "configs/circle.json", "axes": {"a": [1]},
          "cut": {"axis": "b", "metric": "m", "above": 1}}, "cut.axis: must name an axis"),
        ({"base": "configs/circle.json", "axes": {"a": [1]},
          "cut": {"axis": "a", "metric": "m", "above": "1"}}, "cut.above: must be a number"),
        ({"base": "configs/circle.json", "axes": {"a": [1]},
          "cut": {"axis": "a", "metric": "m x", "above": 1}}, "cut.metric: must be a metric's"),
        ({"base": "configs/circle.json", "axes": {"a": [1]},
          "cut": {"axis": "a", "metric": "m", "above": 1, "per": 2}}, "cut.per: must be a"),
        ({"base": "configs/circle.json", "axes": {"a": [1]},
          "cut": {"axis": "a", "metric": "m", "above": 1, "below": 0}}, "cut.below: unknown key"),
        ({"base": "configs/circle.json", "columns": "solver"}, "columns: must be an array"),
        ({"base": "configs/circle.json", "columns": ["status"]},
         "columns[0]: status is already a column"),
        ({"base": "configs/circle.json", "axes": {"a": [1]}, "columns": ["a"]},
         "columns[0]: a is already a column"),
        ({"base": "configs/circle.json", "axes": {"a": [1]}, "name": "r-{b}"},
         "name: {b} names no axis of the sweep"),
        ({"base": "configs/circle.json", "axes": {"a": [1]}, "name": "r-{seed}"},
         "name: {seed}: the sweep has no seeds"),
        ({"base": "configs/circle.json", "axes": {"a": [1, 2]}, "name": "r"},
         "axes: runs 0 and 1 would both be named r"),
        ({"base": "configs/circle.json", "axes": {"a": [{"name": "x y", "b": 1}]}},
         "axes.a[0].name: must be a name part"),
    ]

    def test_each_bad_file_is_one_line_naming_the_key_exit_two_and_writes_nothing(self):
        check_bad_files(self, SWEEP, "sweep", self.cases + [("{not json", "malformed JSON")])


@unittest.skipUnless(os.environ.get("MPCBENCH"), "MPCBENCH names no mpcbench binary")
class RealSweep(unittest.TestCase):
    def test_a_tiny_sweep_collects_a_row_per_run_and_a_rerun_skips_them(self):
        tmp = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, tmp)
        path = os.path.join(tmp, "tiny.json")
        with open(path, "w") as f:
            json.dump({"base": "configs/circle.json", "set": ["duration_s=0.3"],
                       "axes": {"solver.name": ["agd", "ddp"]}}, f)
        out = os.path.join(tmp, "out")
        command = [sys.executable, *SWEEP, path, "--mpcbench", os.environ["MPCBENCH"], "--out", out]
        first = subprocess.run(command, capture_output=True, text=True, cwd=tmp)
        self.assertEqual(first.returncode, 0, first.stderr + first.stdout)
        with open(os.path.join(out, "sweep.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([r["solver.name"] for r in rows], ["agd", "ddp"])
        self.assertEqual([r["status"] for r in rows], ["ok", "ok"])
        self.assertGreater(float(rows[0]["tracking_error_mm.rms"]), 0)
        table = results.read(os.path.join(out, "sweep.json"), "sweep")
        self.assertEqual((table["kind"], table["schema"]), ("sweep", 1))
        self.assertEqual(len(table["rows"]), 2)
        self.assertEqual(table["rows"][1]["run"], "name-ddp")

        again = subprocess.run(command, capture_output=True, text=True, cwd=tmp)
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertEqual(again.stdout.count("up to date, skipped"), 2, again.stdout)

        # A run without its stamp (killed before it was written) does not count.
        os.remove(os.path.join(out, "runs", "name-agd.stamp"))
        collect = subprocess.run(command + ["--collect-only"], capture_output=True, text=True)
        self.assertEqual(collect.returncode, 1)
        self.assertIn("1 of 2 runs have no up-to-date result: name-agd", collect.stderr)

        # An up-to-date result of another kind is refused in one line naming it.
        self.assertEqual(subprocess.run(command, capture_output=True, text=True).returncode, 0)
        metrics = os.path.join(out, "runs", "name-ddp.json")
        with open(metrics) as f:
            doc = json.load(f)
        with open(metrics, "w") as f:
            json.dump(dict(doc, kind="soak"), f)
        collect = subprocess.run(command + ["--collect-only"], capture_output=True, text=True)
        self.assertEqual(collect.returncode, 1)
        self.assertEqual(collect.stderr,
                         f"sweep: {metrics}: kind: is \"soak\", expected \"run\"\n")


if __name__ == "__main__":
    unittest.main()
