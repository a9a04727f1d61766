#!/usr/bin/python3
"""Writes OUTDIR/REPORT.md from the result files of `make reproduce`.

Usage: report.py OUTDIR [--reference REFDIR]

Reads OUTDIR/runs/*.json (and *.json.gz): metrics of `mpcbench run` and studies
of `mpcbench solve`, told apart by their contents; the CSV of the DDP circle
run; OUTDIR/microbench.json (`make bench`) and the robustness studies'
tables OUTDIR/robustness/*/sweep.json (`make robustness`) and OUTDIR/frontier/
(`make frontier`) when present; and
links the figures in OUTDIR/figures/ and the videos in OUTDIR/videos/ (when
present). Every number in the report comes from these files, except the
paper's claims (PAPER), labelled as such. With --reference, prints each
run's headline metrics new / reference (the reference's files have the same
layout; a missing reference directory is a note, not an error).
"""
import argparse
import glob
import os

import constraints
import fidelity
import frontier
import robots_tasks
import robustness
from common import (PAPER_SOLVERS, fail, is_reference, read_csv, read_json, read_result, results,
                    solver_label, solver_order, solver_params, study_reference, study_solvers)

# The paper's claims and the reference measurements of configs/paper-setup.md.
PAPER = {
    "agd_iterations": (8, ""),
    "ddp_iterations": (2, " (3 in the recorded data set)"),
    "speedup": "~4x (AGD/DDP ~0.25)",
    "speedup_crocoddyl": 0.82,
    "comparable": "comparable (paper figures 2 and 3)",
    "pushes": "compliant, keeps tracking (paper figure 1)",
    "crocoddyl_agd_after_8": 0.42,
    "crocoddyl_ddp_optimum": 0.0777,
    # The authors' real-robot recordings of an earlier circle (SQP, FDDP).
    "robot_rms_mm": "84.9 (SQP) and 85.4 (FDDP)",
    "robot_offset_x_mm": 71,
}
COMPARABLE = 0.10  # "comparable": within 10 % of DDP (this report's reading of the claim)
QUALITY = 0.10  # "good": tracking rms within 10 % of the scenario's reference run
SPEEDUP_BAND = (3.0, 5.0)  # "about 4x"
BUSY = 1.25  # a run's mean solve time over its median beyond which the machine was busy
# An equal-compute run's calibration slope over its own post-run slope beyond 1 +- DRIFT:
# the machine ran at another speed while calibrating than while looping.
DRIFT = 0.15
FIGURES = [
    ("path_under_pushes", "Figure 1: end-effector path under the pushes, AGD and DDP (paper budgets)"),
    ("running_cost", "Figure 2: running cost over the scored window, AGD and DDP (paper budgets)"),
    ("ee_position", "Figure 3: end-effector x, y, z against time, with the target and Ipopt's run"),
    ("convergence", "Figure 4: convergence study, suboptimality against iterations and wall time"),
    ("solver_bars", "Figure 5: tracking error and solve time per solver, paper budget and equal compute"),
    ("constraints_paths", "Figure 6: the constrained scenarios: the end-effector path against the "
     "table (circle-wall), the limited joint against time (circle-joint-limit)"),
]
# What harness/orchestration/reproduce.sh renders with `mpcbench render` into OUTDIR/videos/.
VIDEOS = [
    ("disturbance-agd-ddp.mp4", "the disturbance scenario, AGD (left) and DDP (right) at the paper budgets"),
    ("circle-agd.mp4", "the circle, AGD at the paper budget"),
]
PUSH_FRAMES = [("push_frames", "AGD (left) and DDP (right) halfway through each push (frames of the video)")]
BENCH_FIGURES = [
    ("scaling", "Time per iteration against the horizon (`make bench`)"),
    ("time_split", "Where an iteration's time goes (`make bench`)"),
]


def load(outdir, skip_unreadable=False):
    """({name: metrics}, {name: solve study}) from OUTDIR/runs. With skip_unreadable (the
    reference's files, which may be of an older schema) a file that is not a run or a solve
    study of this schema is a note and left out; else it is the one-line error."""
    runs, studies = {}, {}
    paths = sorted(glob.glob(os.path.join(outdir, "runs", "*.json")) +
                   glob.glob(os.path.join(outdir, "runs", "*.json.gz")))
    for path in paths:
        name = os.path.basename(path).split(".json")[0]
        if skip_unreadable:
            try:
                doc = results.read(path, ("run", "solve"))
            except results.ResultError as e:
                print(f"report: note: {e}; not compared (regenerate the reference)")
                continue
        else:
            doc = read_result(path, ("run", "solve"))
        (studies if doc["kind"] == "solve" else runs)[name] = doc
    if not runs:
        fail(f"{outdir}/runs: no result files (run harness/orchestration/reproduce.sh first)")
    return runs, studies


def kind(m):
    """'paper', 'equal' or 'reference' (the reference solver, by its roles: Ipopt solved to
    convergence)."""
    if is_reference(m):
        return "reference"
    return "equal" if m["budget"]["mode"] == "equal_compute" else "paper"


def find(runs, scenario, solver, which):
    for m in runs.values():
        if (m["scenario"] == scenario and (solver is None or m["solver"] == solver)
                and kind(m) == which):
            return m
    fail(f"no {which} run of {solver or 'any solver'} on {scenario} in the results")


def study_by_horizon(studies):
    by = {}
    for name, study in studies.items():
        missing = [s for s in PAPER_SOLVERS if s not in study["solvers"]]
        if study_reference(study) is None:
            missing.append("reference solver (no solver's roles say \"reference\")")
        if missing:
            fail(f"{name}: the solve study has no {', '.join(missing)}")
        by[study["config"]["ocp"]["horizon"]] = study
    if not by:
        fail("no solve study (`mpcbench solve`) in the results")
    return by


def num(x, digits=4):
    if x is None:
        return "—"
    if isinstance(x, int):
        return str(x)
    return f"{x:.{digits}g}"


def percent(fraction):
    return "—" if fraction is None else f"{100 * fraction:.2f} %"


def ratio_text(a, b):
    return "—" if a is None or b in (None, 0) else f"{a / b:.3f}"


def status_text(m):
    if m["status"] == "ok":
        return "ok"
    t = m["diverged_at_cycle"] * m["plant_timestep_s"]
    return f"diverged at {t:.2f} s ({m['divergence']})"


def quality_reference(runs, scenario):
    """(run, description) the scenario's runs are judged against, or (None, why not)."""
    finished = [m for m in runs.values() if m["scenario"] == scenario and m["status"] == "ok"]
    references = [m for m in finished if kind(m) == "reference"]
    if references:
        return references[0], f"{references[0]['solver']}'s run"
    if not finished:
        return None, "none (no run finished)"
    best = min(finished, key=lambda m: m["tracking_error_mm"]["rms"])
    return best, f"{best['solver']} at {budget_text(best)} (no reference run on this scenario)"


def quality_text(m, reference):
    if reference is None:
        return "no reference"
    if m is reference:
        return "reference"
    if m["status"] != "ok":
        return "**poor** (diverged)"
    ratio = m["tracking_error_mm"]["rms"] / reference["tracking_error_mm"]["rms"]
    return f"good ({ratio:.3f}x)" if ratio <= 1 + QUALITY else f"**poor** ({ratio:.3f}x)"


def iteration_cost_text(m):
    """The fitted cost per iteration + the per-solve intercept, and the whole-solve mean."""
    fit = m.get("per_iteration_fit", {})
    whole = num(m["time_per_iteration"]["mean_us"])
    if fit.get("per_iteration_us") is None:
        return f"— ({whole})"
    return f"{fit['per_iteration_us']:.2f} + {fit['intercept_us']:.1f} ({whole})"


def budget_text(m):
    b = m["budget"]
    if kind(m) == "reference":
        return f"≤ {b['iterations']} it to {b['tolerance']:g} (ideal reference, not real time)"
    if b["mode"] == "equal_compute":
        return f"equal compute {b['wall_us']:g} us → {b['iterations']} it"
    return f"{b['iterations']} it" if b["mode"] == "iterations" else f"{b['mode']} {b['wall_us']:g} us"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def ordered(runs, scenario):
    order = {"paper": 0, "equal": 1, "reference": 2}
    chosen = [m for m in runs.values() if m["scenario"] == scenario]
    solvers = solver_order(m["solver"] for m in chosen)
    return sorted(chosen, key=lambda m: (order[kind(m)], solvers.index(m["solver"]), solver_label(m)))


def constraint_table(runs, scenario):
    """Per run and constraint family its violation metrics, or None without constraints."""
    rows = []
    for m in ordered(runs, scenario):
        for family, v in m.get("constraints", {}).items():
            rows.append([solver_label(m), budget_text(m), family, num(v["max_violation"]),
                         num(v["violation_integral"]), percent(v["violating_fraction"])])
    if not rows:
        return None
    return table(["solver", "budget", "family", "max violation", "integral (unit s)",
                  "cycles violating > 1e-4"], rows)


def multiplier_carry_text(runs, scenario):
    """Per solver run both with its multipliers carried over and reset every cycle (same
    budget): which violated less, measured; None without such pairs."""
    chosen = [m for m in ordered(runs, scenario) if m.get("constraints")]
    sentences = []
    for m in chosen:
        if solver_params(m).get("reset_multipliers"):
            continue
        reset = [r for r in chosen if r["solver"] == m["solver"] and r["budget"] == m["budget"]
                 and solver_params(r).get("reset_multipliers")]
        if not reset:
            continue
        for family, carried in m["constraints"].items():
            other = reset[0]["constraints"][family]
            less = ("carrying them over violates less" if
                    carried["violation_integral"] < other["violation_integral"] else
                    "carrying them over does **not** violate less")
            sentences.append(
                f"`{m['solver']}` at {budget_text(m)}, `{family}`: {less} (max "
                f"{num(carried['max_violation'])} carried against {num(other['max_violation'])} "
                f"reset, integral {num(carried['violation_integral'])} against "
                f"{num(other['violation_integral'])}; tracking rms "
                f"{num(m['tracking_error_mm']['rms'])} against "
                f"{num(reset[0]['tracking_error_mm']['rms'])} mm).")
    if not sentences:
        return None
    return "Multipliers carried from cycle to cycle against reset every cycle: " + " ".join(
        sentences)


def scenario_table(runs, scenario):
    reference, _ = quality_reference(runs, scenario)
    rows = []
    for m in ordered(runs, scenario):
        e, s = m["tracking_error_mm"], m["solve_time_us"]
        rows.append([solver_label(m), budget_text(m), num(e["rms"]), num(e["p95"]), num(e["max"]),
                     num(m["running_cost"]["mean"]), num(s["mean"]), num(s["p99"]),
                     num(m["iterations_per_cycle"]["mean"]), iteration_cost_text(m),
                     f"{m['deadline_misses']} of {m['cycles']} (> {m['budget']['deadline_us']:g} us)",
                     percent(m["torque_saturation_fraction"]), status_text(m),
                     quality_text(m, reference)])
    return table(["solver", "budget", "tracking rms mm", "p95 mm", "max mm", "running cost mean",
                  "solve mean us", "solve p99 us", "it/cycle",
                  "us/it: fit + intercept us (solve / it)", "deadline misses", "torque saturated",
                  "status", "quality"], rows)


def push_table(runs):
    chosen = [m for m in ordered(runs, "disturbance") if m.get("pushes")]
    if not chosen:
        return "(no disturbance run with pushes)"
    header = ["solver", "budget"] + [
        f"push {n} at {p['start_s']:g} s, ({', '.join(f'{f:g}' for f in p['force_n'])}) N"
        for n, p in enumerate(chosen[0]["pushes"], 1)]
    rows = []
    for m in chosen:
        cells = []
        for p in m["pushes"]:
            if p["peak_deviation_mm"] is None:
                cells.append("— (diverged before)")
                continue
            recovery = f"{p['recovery_time_s']:.3f} s" if p["recovered"] else "not recovered"
            cells.append(f"{num(p['peak_deviation_mm'])} mm / {recovery}")
        rows.append([m["solver"], budget_text(m)] + cells)
    return table(header, rows)


def gap(cost, j_star):
    return (cost - j_star) / abs(j_star)


def first_reaching(iterations, j_star, target):
    """1-based index of the first iteration with a gap <= target, or None."""
    for k, it in enumerate(iterations, 1):
        if gap(it["cost"], j_star) <= target:
            return k
    return None


def convergence_rows(study):
    j_star = study["solvers"][study_reference(study)]["final_cost"]
    rows = []
    for name in study_solvers(study):
        s = study["solvers"][name]
        its = s["iterations"]
        best = min(range(len(its)), key=lambda k: its[k]["cost"])
        after = [num(gap(its[k - 1]["cost"], j_star), 3) if len(its) >= k else "—" for k in (1, 2, 8)]
        rows.append([name, num(s["initial_cost"]), *after, num(gap(s["final_cost"], j_star), 3),
                     f"{num(gap(its[best]['cost'], j_star), 3)} (it {best + 1})",
                     f"{s['elapsed_us'] / len(its):.1f}", s["status"]])
    return j_star, table(["solver", "initial cost", "gap after 1 it", "after 2", "after 8",
                          f"after {len(study['solvers'][PAPER_SOLVERS[0]]['iterations'])}",
                          "best gap (at)", "us/it",
                          "status"], rows)


def iteration_ratio(agd, ddp, cal_agd, cal_ddp):
    """(AGD / DDP cost per iteration, the lines that show it): the slopes of the paper-budget
    runs' per_iteration_fit, with their intercepts; then the equal-compute calibrations' and
    the loop's whole-solve ratio. Results written before per_iteration_fit take the
    calibrations' slopes."""
    calibrated = cal_agd["per_iteration_us"] / cal_ddp["per_iteration_us"]
    loop = agd["time_per_iteration"]["mean_us"] / ddp["time_per_iteration"]["mean_us"]
    lines = [f"equal-compute calibrations ({quantile_text(cal_agd)}): slopes "
             f"{cal_agd['per_iteration_us']:.2f} / {cal_ddp['per_iteration_us']:.2f} us/it = "
             f"{calibrated:.2f}, intercepts {cal_agd['intercept_us']:.1f} / "
             f"{cal_ddp['intercept_us']:.1f} us",
             f"whole solve / iterations in the loop, overhead included: {loop:.2f} "
             f"({agd['time_per_iteration']['mean_us']:.1f} / "
             f"{ddp['time_per_iteration']['mean_us']:.1f} us)"]
    fit_agd, fit_ddp = agd.get("per_iteration_fit", {}), ddp.get("per_iteration_fit", {})
    if fit_agd.get("per_iteration_us") is None or fit_ddp.get("per_iteration_us") is None:
        return calibrated, [f"**{calibrated:.2f}** from the calibrations: these results have no "
                            "per_iteration_fit (written before it existed)"] + lines
    slope = fit_agd["per_iteration_us"] / fit_ddp["per_iteration_us"]
    return slope, [f"**{slope:.2f}**: slopes of the paper-budget circle runs' per_iteration_fit "
                   f"{fit_agd['per_iteration_us']:.2f} / {fit_ddp['per_iteration_us']:.2f} us/it, "
                   f"intercepts (per solve) {fit_agd['intercept_us']:.1f} / "
                   f"{fit_ddp['intercept_us']:.1f} us"] + lines


def quantile_text(calibration):
    # Calibrations before the p99 rule fitted the medians and recorded no quantile.
    return f"p{100 * calibration.get('quantile', 0.5):g}"


def verdict_comparable(a, b):
    if a is None or b is None:
        return "no data"
    if abs(a / b - 1) <= COMPARABLE:
        return f"agrees (within {COMPARABLE:.0%})"
    return f"**differs**: AGD/DDP = {a / b:.2f}"


def claims(runs, studies):
    rows = []
    a_name, d_name = PAPER_SOLVERS
    agd_eq, ddp_eq = find(runs, "circle", a_name, "equal"), find(runs, "circle", d_name, "equal")
    cal_agd, cal_ddp = agd_eq["budget"]["calibration"], ddp_eq["budget"]["calibration"]
    for name, run, (claim, note) in (("AGD", agd_eq, PAPER["agd_iterations"]),
                                     ("DDP", ddp_eq, PAPER["ddp_iterations"])):
        cal = run["budget"]["calibration"]
        n = cal["iterations"]
        drift = calibration_drift(run)
        drift_text = "" if drift is None else (
            f"; the run's own post-run slope {run['per_iteration_fit']['per_iteration_us']:.2f} "
            f"us/it, calibration / post-run {drift:.2f}"
            + ("" if abs(drift - 1) <= DRIFT else ": **the machine's speed changed between the "
               "calibration and the loop**"))
        rows.append([f"{name} iterations per 1 ms cycle", f"{claim}{note}",
                     f"{n} (calibrated at {quantile_text(cal)}: {cal['intercept_us']:.1f} us + "
                     f"{cal['per_iteration_us']:.2f} us/it{drift_text})",
                     "agrees" if n == claim else f"**differs**: {n}, not {claim}"])

    agd, ddp = find(runs, "circle", a_name, "paper"), find(runs, "circle", d_name, "paper")
    slope, measured = iteration_ratio(agd, ddp, cal_agd, cal_ddp)
    speedup = 1 / slope
    in_band = SPEEDUP_BAND[0] <= speedup <= SPEEDUP_BAND[1]
    rows.append(["time per iteration, AGD / DDP",
                 f"{PAPER['speedup']}; Crocoddyl + the authors' AGD on a machine like this "
                 f"(configs/paper-setup.md): {PAPER['speedup_crocoddyl']}",
                 "<br>".join(measured),
                 "agrees" if in_band else f"**differs**: AGD is {speedup:.1f}x faster per iteration, not ~4x"])

    for label, which in (("paper budgets", "paper"), ("equal compute, 1 ms", "equal")):
        a, d = find(runs, "circle", a_name, which), find(runs, "circle", d_name, which)
        ca, cd = a["running_cost"]["mean"], d["running_cost"]["mean"]
        ta, td = a["tracking_error_mm"]["rms"], d["tracking_error_mm"]["rms"]
        rows.append([f"running cost, AGD vs DDP ({label}, circle)", PAPER["comparable"],
                     f"mean {num(ca)} vs {num(cd)} (AGD/DDP {ratio_text(ca, cd)})",
                     verdict_comparable(ca, cd)])
        rows.append([f"tracking error rms, AGD vs DDP ({label}, circle)", PAPER["comparable"],
                     f"{num(ta)} vs {num(td)} mm (AGD/DDP {ratio_text(ta, td)})",
                     verdict_comparable(ta, td)])

    cells, recovered_all = [], True
    for solver in PAPER_SOLVERS:
        m, plain = find(runs, "disturbance", solver, "paper"), find(runs, "circle", solver, "paper")
        pushes = m.get("pushes", [])
        recovered = sum(p["recovered"] for p in pushes)
        recovered_all &= m["status"] == "ok" and recovered == len(pushes)
        peaks = ", ".join(num(p["peak_deviation_mm"], 3) for p in pushes)
        slowest = max((p["recovery_time_s"] for p in pushes if p["recovered"]), default=None)
        cells.append(f"{solver.upper()}: {status_text(m)}; peak deviation {peaks} mm; recovered "
                     f"{recovered} of {len(pushes)} (slowest {num(slowest, 3)} s); tracking rms "
                     f"{num(m['tracking_error_mm']['rms'])} mm with pushes, "
                     f"{num(plain['tracking_error_mm']['rms'])} without")
    rows.append(["behaviour under pushes (paper budgets)", PAPER["pushes"], "<br>".join(cells),
                 "agrees: both recover after every push and keep tracking" if recovered_all
                 else "**differs**: not every push is recovered from"])

    for horizon, study in sorted(study_by_horizon(studies).items()):
        reference = study_reference(study)
        j_star = study["solvers"][reference]["final_cost"]
        agd_its = study["solvers"][a_name]["iterations"]
        ddp_its = study["solvers"][d_name]["iterations"]
        target = gap(ddp_its[min(2, len(ddp_its)) - 1]["cost"], j_star)
        reached = first_reaching(agd_its, j_star, target)
        best = min(gap(it["cost"], j_star) for it in agd_its)
        after8 = gap(agd_its[min(8, len(agd_its)) - 1]["cost"], j_star)
        dt = study["config"]["ocp"]["dt_s"]
        rows.append([f"convergence study, N = {horizon}, dt = {dt:g} s",
                     "no open-loop study in the paper; the authors' AGD "
                     f"(configs/paper-setup.md, N = 5): "
                     f"cost {PAPER['crocoddyl_agd_after_8']} after 8 it vs DDP's optimum "
                     f"{PAPER['crocoddyl_ddp_optimum']}",
                     f"J* = {j_star:.6g} ({reference}). DDP's gap after 2 it: {target:.2g}; "
                     f"AGD's after 8: "
                     f"{after8:.3g} (cost {agd_its[min(8, len(agd_its)) - 1]['cost']:.4g}), best in "
                     f"{len(agd_its)}: {best:.3g}",
                     f"AGD reaches DDP's 2-iteration accuracy after {reached} it" if reached
                     else f"AGD never reaches DDP's 2-iteration accuracy in {len(agd_its)} it"])

    agd_rt = agd["solve_time_us"]
    if agd_rt["p99"] <= agd["budget"]["deadline_us"]:
        verdict = "agrees"
    elif timing_spread(runs)[1] > BUSY:
        verdict = "not measurable here: the machine was busy (timing check above)"
    else:
        verdict = "**differs**: more than 1 % of the solves exceed the cycle"
    rows.append([f"1 kHz: AGD's {agd['budget']['iterations']} iterations fit the 1 ms cycle",
                 "yes (the paper's closed loop runs at 1 kHz)",
                 f"solve mean {agd_rt['mean']:.0f} us, p99 {agd_rt['p99']:.0f} us, max "
                 f"{agd_rt['max']:.0f} us; {agd['deadline_misses']} of {agd['cycles']} solves "
                 f"> {agd['budget']['deadline_us']:g} us", verdict])
    return table(["claim", "paper", "this run", "verdict"], rows)


def ocp_note(outdir, runs):
    """The OCP's own offset from the circle, measured on the DDP run and the reference's."""
    d_name = PAPER_SOLVERS[1]
    ddp = find(runs, "circle", d_name, "paper")
    ts = read_csv(os.path.join(outdir, "runs", ddp["time_series"]))
    start, end = ddp["scored_window_s"]
    window = [i for i, t in enumerate(ts["t_s"]) if start <= t < end]
    dx = [1e3 * (ts["ee_x_m"][i] - ts["target_x_m"][i]) for i in window]
    ddp_eq, ipopt = find(runs, "circle", d_name, "equal"), find(runs, "circle", None, "reference")
    return (
        f"**On the tracking errors.** At the paper's q0 the end effector of this model is "
        f"{ts['tracking_error_mm'][0]:.1f} mm from the circle's start point (the error at t = 0). "
        f"The OCP regularises the state towards q0, so its optimum holds the arm off the circle: "
        f"over the scored window the end effector is {min(dx):.0f} to {max(dx):.0f} mm in front of "
        f"the circle's plane (x) with DDP. DDP's tracking rms is {ddp['tracking_error_mm']['rms']:.2f} "
        f"mm at {ddp['budget']['iterations']} iterations per cycle, "
        f"{ddp_eq['tracking_error_mm']['rms']:.2f} mm at {ddp_eq['budget']['iterations']}, "
        f"and {ipopt['solver']} solved to convergence every cycle gives "
        f"{ipopt['tracking_error_mm']['rms']:.2f} mm: errors "
        f"of this size are a property of the paper's OCP on this model, not of a solver. "
        f"The authors' real-robot recordings of an earlier circle on the same cost structure "
        f"(r = 0.3 m, N = 10, 500 Hz; configs/paper-setup.md) tracked at "
        f"{PAPER['robot_rms_mm']} mm rms, about {PAPER['robot_offset_x_mm']} mm in front of the "
        f"plane: the same trade-off on the robot.")


def calibration_drift(m):
    """An equal-compute run's calibration slope over its post-run slope, or None."""
    cal = m["budget"].get("calibration", {})
    fit = m.get("per_iteration_fit", {})
    if cal.get("per_iteration_us") is None or not fit.get("per_iteration_us"):
        return None
    return cal["per_iteration_us"] / fit["per_iteration_us"]


def timing_spread(runs):
    """(run, its mean over median solve time): the largest among AGD's runs with status ok
    at a fixed iteration count. Their cycles are the same work (no line search, no
    iterations to convergence), so the spread measures the machine alone; DDP's line
    search and Ipopt's varying iteration counts spread their solve times on a quiet
    machine too (ddp-al 1.26, Ipopt 1.96 in one quiet reference run)."""
    spread = {name: m["solve_time_us"]["mean"] / m["solve_time_us"]["p50"]
              for name, m in runs.items() if m["status"] == "ok" and m["solve_time_us"]["p50"]
              and m["solver"] == PAPER_SOLVERS[0]
              and m["iterations_per_cycle"]["min"] == m["iterations_per_cycle"]["max"]}
    worst = max(spread, key=spread.get)
    return worst, spread[worst]


def build_section(runs):
    builds = {tuple(sorted(m["build"].items())) for m in runs.values()}
    lines = []
    for b in sorted(builds):
        b = dict(b)
        dirty = " (uncommitted changes)" if b.get("git_dirty") else ""
        lines.append(f"- mpcbench from commit `{b.get('git_commit')}`{dirty}, "
                     f"{b.get('compiler')}, {b.get('build_type')}; CPU {b.get('cpu_model')}, "
                     f"{b.get('cores')} cores")
    if len(builds) > 1:
        lines.append("- **the runs come from different builds** (each binary records the "
                     "commit and dirty state of the sources it was built from: the tree was "
                     "rebuilt between the runs, or a stale run was kept)")
    worst, spread = timing_spread(runs)
    busy = ("**the machine was busy during these runs: the timing numbers are not representative**"
            if spread > BUSY else "consistent with a quiet machine")
    lines.append(f"- timing check: over AGD's runs that finished with the same iterations every "
                 f"cycle, a run's mean solve time over its "
                 f"median is at most {spread:.2f} (`{worst}`; preempted solves make it grow), "
                 f"{busy} (threshold {BUSY:g})")
    drifts = {name: calibration_drift(m) for name, m in sorted(runs.items())
              if m["budget"]["mode"] == "equal_compute"}
    drifts = {name: d for name, d in drifts.items() if d is not None}
    if drifts:
        off = [name for name, d in drifts.items() if abs(d - 1) > DRIFT]
        lines.append("- calibration check: each equal-compute run's calibration slope over the "
                     "slope of its own problems timed after the run: "
                     + ", ".join(f"`{name}` {d:.2f}" for name, d in drifts.items())
                     + (f"; **outside 1 ± {DRIFT:g} for {', '.join(off)}: the machine's speed "
                        "changed between the calibration and the loop, so those counts are not "
                        "what the budget holds on a steady machine**" if off else
                        f"; all within 1 ± {DRIFT:g}"))
    return "\n".join(lines)


def microbench_section(outdir):
    path = os.path.join(outdir, "microbench.json")
    if not os.path.exists(path):
        return None
    doc = read_json(path)
    rows = [[b["run_name"], f"{b['real_time']:.4g}", b["time_unit"]]
            for b in doc.get("benchmarks", []) if b.get("aggregate_name") == "median"]
    if not rows:
        return "`microbench.json` holds no median aggregates."
    date = doc.get("context", {}).get("date", "an unknown date")
    parts = [f"Medians of `make bench` (`microbench.json`, run on {date}):",
             table(["benchmark", "median real time", "unit"], rows)]
    return "\n\n".join(parts + figure_links(outdir, BENCH_FIGURES))


def figure_links(outdir, figures):
    return [f"{caption}\n\n![{caption}](figures/{stem}.png)" for stem, caption in figures
            if os.path.exists(os.path.join(outdir, "figures", f"{stem}.png"))]


def video_section(outdir):
    """Links to the videos that exist and the strip of frames at the pushes, or None."""
    links = [f"- [{name}](videos/{name}): {caption}" for name, caption in VIDEOS
             if os.path.exists(os.path.join(outdir, "videos", name))]
    if not links:
        return None
    intro = ("The recorded joint positions replayed in MuJoCo at 30 frames per second of "
             "simulated time: the target path (green), the end effector's path (blue), the push "
             "force (red arrow) while it acts.")
    return "\n\n".join([intro, "\n".join(links)] + figure_links(outdir, PUSH_FRAMES))


def write_report(outdir):
    all_runs, studies = load(outdir)
    # Labelled runs are variants (configs/README.md, `label`): the fidelity section's.
    runs = {name: m for name, m in all_runs.items() if not m["config"].get("label")}
    if not runs:
        fail(f"{outdir}/runs: every run has a label; the main tables need unlabelled runs")
    scenarios = sorted({m["scenario"] for m in runs.values()})
    parts = [
        "# Reproducing \"Accelerated gradient descent for high frequency MPC\"",
        "Written by `plots/report.py` from the result files beside it (`runs/`, `figures/`); "
        "`make reproduce` regenerates everything. The jobs ran in parallel, one per core, so "
        "timing fields also reflect whatever else the machine was running.",
        "## Machine and build", build_section(all_runs),
        "## The paper's claims and this run",
        f"\"Agrees\" for comparable quantities means within {COMPARABLE:.0%} of DDP; for the "
        f"speed-up, AGD between {SPEEDUP_BAND[0]:g}x and {SPEEDUP_BAND[1]:g}x faster per iteration. "
        "Nothing here is tuned to match the paper.",
        claims(runs, studies), ocp_note(outdir, runs)]
    for scenario in scenarios:
        window = next(m for m in runs.values() if m["scenario"] == scenario)["scored_window_s"]
        _, reference = quality_reference(runs, scenario)
        parts += [f"## Scenario `{scenario}`",
                  f"Scored window {window[0]:g} to {window[1]:g} s; solve times over all cycles. "
                  "Status \"ok\" only means that the run did not diverge. Quality: \"good\" "
                  f"when the run finished with a tracking rms within {QUALITY:.0%} of the "
                  "reference run's (the ratio in brackets), else \"poor\"; the reference is "
                  "the reference solver's run (its roles; Ipopt solved to convergence every "
                  "cycle) on the same scenario or, without "
                  "such a run, the finished run with the lowest rms. Here it is "
                  f"{reference}. us/it: the slope b of the run's `per_iteration_fit` (t = a + b k "
                  "on 100 of its own problems, timed after the run) + its intercept a, the "
                  "per-solve overhead; in brackets the whole solve time over the iterations, "
                  "overhead included.",
                  scenario_table(runs, scenario)]
        violations = constraint_table(runs, scenario)
        if violations:
            parts += ["Constraint violation v = max(0, max_i g_i) at the plant's state, per family, "
                      "over the scored window (m for `ee_half_spaces`, rad for `joint_position`, "
                      "rad/s for `joint_velocity`); of these solvers only `agd-al`, `ddp-al` and "
                      "`ipopt` see these families.",
                      violations]
            carry = multiplier_carry_text(runs, scenario)
            if carry:
                parts.append(carry)
        if scenario == "disturbance":
            parts += ["Per push: peak deviation from the same run without pushes, and the time "
                      "from the push's end until the deviation stays below its threshold.",
                      push_table(runs)]
    parts += constraints.section(all_runs)
    parts += fidelity.section(all_runs)
    parts += robustness.section(os.path.join(outdir, "robustness"))
    parts += frontier.section(os.path.join(outdir, "frontier"))
    parts += robots_tasks.section(all_runs.values(), os.path.join(outdir, "figures"))
    parts.append("## Convergence study (`mpcbench solve`, open loop from u = g(q0))")
    for horizon, study in sorted(study_by_horizon(studies).items()):
        j_star, rows = convergence_rows(study)
        parts += [f"N = {horizon}, dt = {study['config']['ocp']['dt_s']:g} s; the gap is "
                  f"(J - J*) / |J*| with J* = {j_star:.8g}, the final cost of "
                  f"{study_reference(study)} (the reference).", rows]
    parts += ["## Figures"] + figure_links(outdir, FIGURES)
    videos = video_section(outdir)
    if videos:
        parts += ["## Videos", videos]
    bench = microbench_section(outdir)
    if bench:
        parts += ["## Microbenchmarks", bench]
    path = os.path.join(outdir, "REPORT.md")
    with open(path, "w") as f:
        f.write("\n\n".join(parts) + "\n")
    print(f"wrote {path}")
    return all_runs, studies


def headline(runs, studies):
    """{(file, metric): value} of the numbers compared against the reference."""
    values = {}
    for name, m in runs.items():
        values[(name, "tracking rms mm")] = m["tracking_error_mm"]["rms"]
        values[(name, "solve mean us")] = m["solve_time_us"]["mean"]
    for name, study in studies.items():
        for solver in study_solvers(study):
            if solver in study["solvers"]:
                s = study["solvers"][solver]
                values[(name, f"{solver} final cost")] = s["final_cost"]
                values[(name, f"{solver} us/it")] = s["elapsed_us"] / len(s["iterations"])
    return values


def compare(new, reference):
    if not os.path.isdir(os.path.join(reference, "runs")):
        print(f"report: no reference results in {reference}/runs; nothing to compare")
        return
    ref = headline(*load(reference, skip_unreadable=True))
    print(f"{'file':<28} {'metric':<20} {'new':>11} {'reference':>11} {'new/ref':>8}")
    for key, value in new.items():
        old = ref.get(key)
        print(f"{key[0]:<28} {key[1]:<20} {num(value):>11} {num(old):>11} {ratio_text(value, old):>8}")
    for key in sorted(set(ref) - set(new)):
        print(f"{key[0]:<28} {key[1]:<20} {'(missing)':>11} {num(ref[key]):>11}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("outdir")
    parser.add_argument("--reference")
    args = parser.parse_args()
    runs, studies = write_report(args.outdir)
    if args.reference:
        compare(headline(runs, studies), args.reference)


if __name__ == "__main__":
    main()
