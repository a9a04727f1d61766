#!/usr/bin/python3
"""Tests of plots/report.py's verdicts on synthetic metrics: the quality column and the
AGD / DDP cost per iteration; and of the sections other scripts give it."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "plots"))
import common  # noqa: E402
import fidelity  # noqa: E402
import report  # noqa: E402
import robots_tasks  # noqa: E402
import robustness  # noqa: E402
import solver_bars  # noqa: E402

PLOTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "plots")


def run(solver, rms, status="ok", mode="iterations", fit=None, roles=()):
    """A synthetic metrics file; roles are the solver's (a reference says so, whatever its
    name)."""
    m = {"kind": "run", "schema": 1, "solver_roles": list(roles),
         "solver": solver, "scenario": "circle", "status": status, "config": {"label": ""},
         "tracking_error_mm": {"rms": rms},
         "budget": {"mode": mode, "iterations": 8, "wall_us": 1000, "tolerance": 0},
         "time_per_iteration": {"mean_us": 10.0}}
    if fit is not None:
        m["per_iteration_fit"] = {"per_iteration_us": fit[0], "intercept_us": fit[1]}
    return m


class Quality(unittest.TestCase):
    def test_the_run_whose_roles_say_reference_is_the_reference_where_it_ran(self):
        ipopt, agd = run("ipopt", 70.0, roles=["reference"]), run("agd", 65.0)
        reference, text = report.quality_reference({"a": agd, "b": ipopt}, "circle")
        self.assertIs(reference, ipopt)
        self.assertEqual(text, "ipopt's run")
        self.assertEqual(report.quality_text(ipopt, reference), "reference")
        # By its role, not its name: another solver with the role is the reference, and
        # ipopt without it is not.
        other = run("newton", 80.0, roles=["reference", "handles_constraints"])
        self.assertIs(report.quality_reference({"a": agd, "b": other}, "circle")[0], other)
        plain = run("ipopt", 70.0)
        self.assertIs(report.quality_reference({"a": agd, "b": plain}, "circle")[0], agd)

    def test_without_ipopt_the_best_finished_run_is_the_reference(self):
        agd, ddp, gd = run("agd", 99.0), run("ddp", 90.0), run("gd", 10.0, status="diverged")
        reference, text = report.quality_reference({"a": agd, "b": ddp, "c": gd}, "circle")
        self.assertIs(reference, ddp)
        self.assertIn("no reference run", text)
        self.assertEqual(report.quality_reference({"c": gd}, "circle")[0], None)
        self.assertEqual(report.quality_text(agd, None), "no reference")

    def test_good_is_within_ten_percent_of_the_references_rms(self):
        reference = run("ipopt", 100.0, roles=["reference"])
        self.assertEqual(report.quality_text(run("agd", 110.0), reference), "good (1.100x)")
        self.assertEqual(report.quality_text(run("agd", 90.0), reference), "good (0.900x)")
        self.assertEqual(report.quality_text(run("gd", 110.5), reference), "**poor** (1.105x)")

    def test_a_diverged_run_is_poor_whatever_its_rms(self):
        reference = run("ipopt", 100.0, roles=["reference"])
        self.assertEqual(report.quality_text(run("gd", 50.0, status="diverged"), reference),
                         "**poor** (diverged)")


class MultiplierCarry(unittest.TestCase):
    def test_carried_and_reset_runs_of_a_solver_are_compared_and_either_verdict_is_said(self):
        def al(reset, integral, maximum):
            m = run("ddp-al", 45.0)
            m["scenario"] = "circle-wall"
            m["config"]["solver"] = {"params": {"reset_multipliers": True} if reset else {}}
            m["constraints"] = {"ee_half_spaces": {"max_violation": maximum,
                                                   "violation_integral": integral,
                                                   "violating_fraction": 0.01}}
            return m
        runs = {"a": al(False, 1e-4, 1e-3), "b": al(True, 4e-5, 4e-4)}
        text = report.multiplier_carry_text(runs, "circle-wall")
        self.assertIn("carrying them over does **not** violate less", text)
        self.assertIn("max 0.001 carried against 0.0004 reset", text)
        runs["b"]["constraints"]["ee_half_spaces"]["violation_integral"] = 1e-3
        self.assertIn("carrying them over violates less",
                      report.multiplier_carry_text(runs, "circle-wall"))
        self.assertIsNone(report.multiplier_carry_text({"a": runs["a"]}, "circle-wall"))


class TimingCheck(unittest.TestCase):
    def test_only_agds_runs_at_a_fixed_count_measure_the_machine(self):
        def timed(solver, mean, p50, iterations, roles=()):
            m = run(solver, 40.0, roles=roles)
            m["solve_time_us"] = {"mean": mean, "p50": p50}
            m["iterations_per_cycle"] = {"min": iterations[0], "max": iterations[1]}
            return m
        runs = {"agd": timed("agd", 110.0, 100.0, (8, 8)),
                "agd-equal": timed("agd", 150.0, 100.0, (60, 85)),
                "ipopt": timed("ipopt", 177.0, 100.0, (8, 100), ["reference"]),
                "ddp": timed("ddp", 126.0, 100.0, (2, 2))}
        self.assertEqual(report.timing_spread(runs), ("agd", 1.1))
        runs["agd-2"] = timed("agd", 130.0, 100.0, (2, 2))
        self.assertEqual(report.timing_spread(runs), ("agd-2", 1.3))


class Constraints(unittest.TestCase):
    def test_each_family_of_each_run_gets_a_row_and_runs_without_none(self):
        wall = {"max_violation": 0.002, "violation_integral": 0.0015, "violating_fraction": 0.25}
        al, agd = run("agd-al", 70.0), run("agd", 65.0)
        for m in (al, agd):
            m["scenario"] = "circle-wall"
        al["constraints"] = {"ee_half_spaces": wall}
        agd["constraints"] = {"ee_half_spaces": dict(wall, max_violation=0.03)}
        text = report.constraint_table({"a": al, "b": agd}, "circle-wall")
        self.assertIn("| agd | 8 it | ee_half_spaces | 0.03 | 0.0015 | 25.00 % |", text)
        self.assertIn("| agd-al | 8 it | ee_half_spaces | 0.002 |", text)
        self.assertIsNone(report.constraint_table({"c": run("agd", 60.0)}, "circle"))


class IterationCost(unittest.TestCase):
    calibration = {"per_iteration_us": 8.0, "intercept_us": 5.0, "quantile": 0.99}
    ddp_calibration = {"per_iteration_us": 32.0, "intercept_us": 4.0, "quantile": 0.99}

    def test_the_ratio_is_of_the_fitted_slopes_with_the_intercepts_beside(self):
        # Whole-solve times per iteration would give 10 / 10 = 1: the intercepts are overhead.
        agd, ddp = run("agd", 75.0, fit=(9.0, 8.0)), run("ddp", 74.0, fit=(36.0, 5.0))
        ratio, lines = report.iteration_ratio(agd, ddp, self.calibration, self.ddp_calibration)
        self.assertAlmostEqual(ratio, 0.25)
        self.assertIn("9.00 / 36.00 us/it", lines[0])
        self.assertIn("intercepts (per solve) 8.0 / 5.0 us", lines[0])
        self.assertIn("(p99)", lines[1])
        self.assertIn("overhead included: 1.00", lines[2])

    def test_results_without_a_fit_take_the_calibrations_slopes(self):
        ratio, lines = report.iteration_ratio(run("agd", 75.0), run("ddp", 74.0),
                                              {"per_iteration_us": 8.0, "intercept_us": 5.0},
                                              self.ddp_calibration)
        self.assertAlmostEqual(ratio, 0.25)
        self.assertIn("no per_iteration_fit", lines[0])
        self.assertIn("(p50)", lines[1])  # older calibrations fitted the medians

    def test_the_table_cell_shows_slope_intercept_and_the_whole_solve_mean(self):
        self.assertEqual(report.iteration_cost_text(run("agd", 75.0, fit=(8.42, 5.1))),
                         "8.42 + 5.1 (10)")
        self.assertEqual(report.iteration_cost_text(run("agd", 75.0)), "— (10)")



class SolversComeFromTheResultFiles(unittest.TestCase):
    def test_solvers_are_ordered_by_name_and_the_reference_last_by_its_role(self):
        runs = {n: run(n, 70.0) for n in ("agd-al", "ddp", "agd")}
        runs["z"] = run("aaa", 60.0, roles=["reference"])
        self.assertEqual([m["solver"] for m in report.ordered(runs, "circle")],
                         ["agd", "agd-al", "ddp", "aaa"])

    def test_colours_follow_the_names_and_differ_within_a_figure(self):
        names = ["agd", "agd-al", "ddp", "ddp-al", "ddp-box", "gd", "ipopt", "nesterov", "new"]
        colors = common.solver_colors(names)
        self.assertEqual(len(set(colors.values())), len(names))
        self.assertEqual(common.solver_colors(["ddp", "agd"]),
                         {"agd": common.solver_color("agd"), "ddp": common.solver_color("ddp")})

    def test_a_result_of_another_kind_or_schema_is_one_line_exit_two(self):
        import json
        import subprocess
        import tempfile
        with tempfile.TemporaryDirectory() as d:
            for doc, message in ((dict(run("agd", 1.0), kind="solve"),
                                  'kind: is "solve", expected "run"'),
                                 (dict(run("agd", 1.0), schema=0),
                                  "schema: is 0, this code reads 1"),
                                 ({k: v for k, v in run("agd", 1.0).items() if k != "kind"},
                                  'kind: missing (expected "run"')):
                path = os.path.join(d, "x.json")
                with open(path, "w") as f:
                    json.dump(doc, f)
                r = subprocess.run([sys.executable, os.path.join(PLOTS, "solver_bars.py"), path,
                                    "--scenario", "circle", "--out", os.path.join(d, "fig")],
                                   capture_output=True, text=True)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertTrue(r.stderr.startswith(f"solver_bars.py: {path}: {message}"),
                                r.stderr)
                self.assertEqual(r.stderr.count("\n"), 1, r.stderr)
                self.assertFalse(os.path.exists(os.path.join(d, "fig.png")))

    def test_the_bar_figure_takes_every_unlabelled_run_of_its_scenario(self):
        import json
        import tempfile
        variant = run("agd", 40.0)
        variant["config"]["label"] = "suite-v1"
        other = run("ddp", 60.0)
        other["scenario"] = "disturbance"
        docs = [run("agd-al", 50.0), run("agd", 45.0, mode="equal_compute"),
                run("ipopt", 44.0, roles=["reference"]),
                variant, other]
        with tempfile.TemporaryDirectory() as d:
            paths = []
            for i, doc in enumerate(docs):
                paths.append(os.path.join(d, f"{i}.json"))
                with open(paths[-1], "w") as f:
                    json.dump(doc, f)
            paper, equal, reference = solver_bars.classify(paths, "circle")
        self.assertEqual(list(paper), ["agd-al"])
        self.assertEqual(list(equal), ["agd"])
        self.assertEqual(reference["solver"], "ipopt")


class Videos(unittest.TestCase):
    def test_the_section_links_the_videos_there_are_and_shows_the_push_frames(self):
        import tempfile
        with tempfile.TemporaryDirectory() as d:
            self.assertIsNone(report.video_section(d))
            os.makedirs(os.path.join(d, "videos"))
            os.makedirs(os.path.join(d, "figures"))
            for name in ("videos/circle-agd.mp4", "figures/push_frames.png"):
                open(os.path.join(d, name), "w").close()
            text = report.video_section(d)
        self.assertIn("- [circle-agd.mp4](videos/circle-agd.mp4)", text)
        self.assertNotIn("disturbance-agd-ddp.mp4", text)
        self.assertIn("](figures/push_frames.png)", text)


class Fidelity(unittest.TestCase):
    def run_with(self, solver, label, rms, model="iiwa14_authors.xml"):
        m = run(solver, rms)
        m["config"] = {"label": label, "model": "/x/problems/models/" + model, "ee_site": "ee",
                       "ocp": {"horizon": 5, "weights": {"state_reg_terminal": 0.0004}},
                       "solver": {"params": {"adam_eps": 1e-8}}}
        m.update(plant_timestep_s=0.001, scored_window_s=[2.0, 17.0],
                 running_cost={"mean": rms / 100}, warmup={"cost": 0.005})
        return m

    def test_values_come_from_the_run_and_variants_sit_beside_the_main_runs(self):
        runs = {"a": self.run_with("agd", "", 41.6), "d": self.run_with("ddp", "", 41.8),
                "old": self.run_with("agd", "suite-v1", 75.7, "iiwa14.xml")}
        text = "\n\n".join(fidelity.section(runs))
        self.assertIn("| dynamics model | iiwa14_authors.xml | authors' code |", text)
        self.assertIn("| OCP weight `state_reg_terminal` | 0.0004 | authors' code |", text)
        self.assertIn("| ADAM epsilon (theirs: none) | 1e-08 | suite |", text)
        self.assertIn("| tracking rms, circle, agd (mm) | 75.7 | 41.6 |", text)
        self.assertIn("| tracking rms, circle, ddp (mm) | — | 41.8 |", text)

    def test_no_section_without_the_main_agd_run(self):
        self.assertEqual(fidelity.section({"old": self.run_with("agd", "suite-v1", 75.7)}), [])



class Robustness(unittest.TestCase):
    def write_study(self, directory, rows):
        import json
        os.makedirs(os.path.join(directory, "payload"))
        columns = ["run", "plant.payload_kg", "solver", "plant.seed", "status",
                   "tracking_error_mm.rms"]
        with open(os.path.join(directory, "payload", "sweep.json"), "w") as f:
            json.dump({"kind": "sweep", "schema": 1, "sweep": "payload.json", "columns": columns,
                       "rows": rows}, f)

    def row(self, kg, solver, seed, rms, status="ok"):
        return {"run": f"{kg}-{solver}-{seed}", "plant.payload_kg": kg,
                "solver": {"solver.name": solver, "solver.budget.mode": "iterations",
                           "solver.budget.iterations": 8}, "plant.seed": seed,
                "status": status, "tracking_error_mm.rms": rms}

    def test_cells_average_the_seeds_and_the_finding_says_where_rms_doubles(self):
        import tempfile
        with tempfile.TemporaryDirectory() as d:
            self.write_study(d, [self.row(0, "agd", 1, 40.0), self.row(0, "agd", 2, 42.0),
                                 self.row(2, "agd", 1, 90.0), self.row(2, "agd", 2, 80.0, "diverged"),
                                 self.row(4, "agd", 1, None, "diverged"),
                                 self.row(4, "agd", 2, 100.0)])
            text = "\n\n".join(robustness.section(d))
        self.assertIn("| 0 | 41.0 |", text)
        self.assertIn("| 2 | 85.0 (diverged) |", text)
        self.assertIn("| 4 | — (diverged) |", text)
        self.assertIn("doubles at 2; diverged at 2, 4", text)

    def test_no_section_without_studies(self):
        self.assertEqual(robustness.section("/nonexistent/robustness"), [])



class RobotsAndTasks(unittest.TestCase):
    @staticmethod
    def labelled(model, task, solver, rms, mode="iterations", iterations=8, status="ok"):
        m = run(solver, rms, status=status, mode=mode)
        m["budget"]["iterations"] = iterations
        m["config"] = {"label": "robots-tasks", "model": f"/x/problems/models/{model}.xml",
                       "duration_s": 6.0, "task": {"type": task}}
        m["running_cost"] = {"mean": rms / 100}
        m["scored_window_s"] = [2.0, 6.0]
        if task == "trajectory":
            m["config"]["task"]["file"] = "/x/configs/trajectories/arm.csv"
        return m

    def test_models_and_tasks_come_from_the_files_and_others_are_left_out(self):
        runs = [self.labelled("arm", "circle", "agd", 50.0),
                self.labelled("arm", "circle", "ddp", 40.0, iterations=2),
                self.labelled("arm", "circle", "agd", 45.0, mode="equal_compute", iterations=61),
                self.labelled("bot", "trajectory", "ddp", 30.0, iterations=2, status="diverged"),
                run("agd", 10.0)]
        cells = robots_tasks.collect(runs)
        self.assertEqual(sorted(cells), [("arm", "circle"), ("bot", "trajectory (arm.csv)")])
        text = robots_tasks.table(cells)
        self.assertIn("| rms mm, agd 8 | rms mm, ddp 2 |", text)
        self.assertIn("| arm | circle | 50 | 40 | 0.5 | 0.4 | 61 | — | 45 | — |", text)
        self.assertIn("| bot | trajectory (arm.csv) | — | 30 (diverged) |", text)
        self.assertEqual(robots_tasks.section([run("agd", 10.0)], "/nonexistent"), [])


if __name__ == "__main__":
    unittest.main()
