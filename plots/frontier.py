#!/usr/bin/python3
"""The frontier study (`make frontier`): compute against quality, fair tuning, the highest rate.

Usage: frontier.py FRONTIER_DIR --out FIGURES_DIR

Reads the collected tables in FRONTIER_DIR only: solvers/sweep.json (the
iterations sweep, configs/sweeps/frontier-solvers.json), reference/sweep.json
(Ipopt converged every cycle, frontier-reference.json), rate/sweep.json (the
control rates, frontier-rate.json) and tune/tuning.json (harness/orchestration/tune.py).
Draws FIGURES_DIR/frontier_SCENARIO.png (tracking rms and running cost over
Ipopt's against the median compute per cycle, a curve per solver, diverged
runs marked) and FIGURES_DIR/frontier_rate.png, and writes
FRONTIER_DIR/FRONTIER.md, the text report.py puts into REPORT.md (section()).
"""
import json
import os

from common import fail, plt, read_result, save, solver_colors, solver_order, study_parser

CYCLE_US = 1000  # the 1 kHz cycle the frontier's iteration counts are cut at
LEVELS_US = [25, 50, 100, 200, 500, 1000, 5000]  # "at X us per cycle, which solver is best"
MISS_FRACTION = 0.001  # the rate study's bound on deadline misses per cycle
TRACKING = 0.05  # ... and on the tracking rms above the 1 kHz converged reference's
NEAR = 0.01  # "reaches Ipopt's cost": within 1 %


def table(directory, name):
    """A collected sweep table (harness/orchestration/sweep.py), or None when the study was
    not run."""
    path = os.path.join(directory, name, "sweep.json")
    if not os.path.exists(path):
        return None
    return read_result(path, "sweep")


def need_columns(doc, name, columns):
    missing = [c for c in columns if c not in doc["columns"]]
    if missing:
        fail(f"{name}/sweep.json: no column {', '.join(missing)}")


def setting_label(value):
    """The solver of a setting axis value: its solver.name, else its base config's stem."""
    if isinstance(value, dict):
        if "solver.name" in value:
            return value["solver.name"]
        if "base" in value:
            return os.path.splitext(os.path.basename(value["base"]))[0]
    return str(value)


def references(doc):
    """{(scenario, duration_s): row} of the finished Ipopt converged runs."""
    need_columns(doc, "reference", ["reference", "status", "config.duration_s"])
    return {(r["reference"]["scenario"], r["config.duration_s"]): r for r in doc["rows"]
            if r["status"] == "ok"}


def ratio(value, reference):
    return None if value is None or not reference else value / reference


def frontier(doc, refs):
    """{scenario: ({solver: [points in iteration order]}, reference row)}."""
    need_columns(doc, "solvers", ["scenario", "setting", "solver.budget.iterations", "status",
                                  "config.duration_s", "running_cost.mean",
                                  "tracking_error_mm.rms", "solve_time_us.p50"])
    scenarios = {}
    durations = {r["scenario"]: r["config.duration_s"] for r in doc["rows"]
                 if r["config.duration_s"] is not None}
    for row in doc["rows"]:
        scenario = row["scenario"]
        ref = refs.get((scenario, durations.get(scenario)))
        curves, _ = scenarios.setdefault(scenario, ({}, ref))
        curves.setdefault(setting_label(row["setting"]), []).append({
            "iterations": row["solver.budget.iterations"], "status": row["status"],
            "p50": row["solve_time_us.p50"], "rms": row["tracking_error_mm.rms"],
            "rms_ratio": ratio(row["tracking_error_mm.rms"],
                               ref and ref["tracking_error_mm.rms"]),
            "cost_ratio": ratio(row["running_cost.mean"], ref and ref["running_cost.mean"])})
    for curves, _ in scenarios.values():
        for points in curves.values():
            points.sort(key=lambda p: p["iterations"])
    return scenarios


def measured(points):
    return [p for p in points if p["status"] != "cut" and p["p50"] is not None]


def draw_frontier(scenarios, outdir):
    for scenario, (curves, ref) in scenarios.items():
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        for ax, key, label in ((axes[0], "rms_ratio", "tracking rms / Ipopt converged"),
                               (axes[1], "cost_ratio", "running cost / Ipopt converged")):
            top = max([p[key] for ps in curves.values() for p in ps if p[key]] + [2.0])
            colors = solver_colors(curves)
            for solver in solver_order(curves):
                points = measured(curves[solver])
                color = colors[solver]
                ok = [p for p in points if p["status"] == "ok" and p[key] is not None]
                ax.plot([p["p50"] for p in ok], [p[key] for p in ok], "-o", ms=4, color=color,
                        label=solver)
                for p in ok:
                    ax.annotate(str(p["iterations"]), (p["p50"], p[key]), fontsize=6,
                                textcoords="offset points", xytext=(2, 3), color=color)
                bad = [p for p in points if p["status"] != "ok"]
                ax.plot([p["p50"] for p in bad], [p[key] if p[key] else top for p in bad], "x",
                        color="red", ms=9, mew=2)
            ax.axvline(CYCLE_US, color="gray", ls="--", lw=1)
            ax.axhline(1.0, color="black", lw=0.8)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("median compute per cycle, solve_time_us.p50 (us)")
            ax.set_ylabel(label)
            ax.grid(True, which="both", alpha=0.3)
        axes[0].legend(fontsize=8)
        reference = "no Ipopt reference" if ref is None else (
            f"Ipopt converged: {ref['tracking_error_mm.rms']:.2f} mm, cost "
            f"{ref['running_cost.mean']:.4g}")
        fig.suptitle(f"Frontier, {scenario}: numbers are iterations per cycle; red x diverged; "
                     f"dashed: the 1 ms cycle ({reference})", fontsize=9)
        save(fig, os.path.join(outdir, f"frontier_{scenario}"), rect=(0, 0, 1, 0.95))


def best_within(points, level):
    """The point of lowest cost ratio among the finished ones with p50 <= level, or None."""
    ok = [p for p in measured(points) if p["status"] == "ok" and p["cost_ratio"] is not None
          and p["p50"] <= level]
    return min(ok, key=lambda p: p["cost_ratio"]) if ok else None


def cell(p):
    if p["status"] == "cut":
        return "cut"
    text = "—" if p["cost_ratio"] is None else f"{p['cost_ratio']:.3f}"
    text += "" if p["p50"] is None else f" ({p['p50']:.0f} us)"
    return text + ("" if p["status"] == "ok" else f" **{p['status']}**")


def frontier_blocks(scenarios):
    blocks = []
    for scenario, (curves, ref) in scenarios.items():
        solvers = solver_order(curves)
        counts = sorted({p["iterations"] for ps in curves.values() for p in ps})
        rows = ["| solver | " + " | ".join(f"{k} it" for k in counts) + " |",
                "|---|" + "---|" * len(counts)]
        for solver in solvers:
            by = {p["iterations"]: p for p in curves[solver]}
            rows.append(f"| {solver} | " + " | ".join(cell(by[k]) if k in by else ""
                                                      for k in counts) + " |")
        levels = ["| compute per cycle ≤ | " + " | ".join(solvers) + " | best |",
                  "|---|" + "---|" * (len(solvers) + 1)]
        for level in LEVELS_US:
            bests = {s: best_within(curves[s], level) for s in solvers}
            cells = [f"{b['cost_ratio']:.3f} ({b['iterations']} it)" if b else "—"
                     for b in bests.values()]
            ranked = [s for s in solvers if bests[s]]
            winner = min(ranked, key=lambda s: bests[s]["cost_ratio"]) if ranked else None
            levels.append(f"| {level} us | " + " | ".join(cells) + " | " +
                          (f"**{winner}**" if winner else "none") + " |")
        words = []
        for solver in solvers:
            points = measured(curves[solver])
            near = next((p for p in points if p["status"] == "ok" and p["cost_ratio"] is not None
                         and p["cost_ratio"] <= 1 + NEAR), None)
            diverged = [str(p["iterations"]) for p in points if p["status"] != "ok"]
            cut = [p for p in curves[solver] if p["status"] == "cut"]
            text = (f"within {NEAR:.0%} of Ipopt's cost from {near['iterations']} it "
                    f"({near['p50']:.0f} us)" if near else
                    f"never within {NEAR:.0%} of Ipopt's cost")
            if diverged:
                text += f"; diverged at {', '.join(diverged)} it"
            last = points[-1] if points else None
            if last and last["p50"] > CYCLE_US:
                text += (f"; {last['iterations']} it take {last['p50']:.0f} us per cycle "
                         f"(> {CYCLE_US} us)" + (f", {len(cut)} higher counts cut" if cut else ""))
            words.append(f"**{solver}**: {text}")
        reference = ("no finished Ipopt converged run: ratios are empty" if ref is None else
                     f"Ipopt converged every cycle: tracking rms {ref['tracking_error_mm.rms']:.2f}"
                     f" mm, running cost {ref['running_cost.mean']:.5g}")
        blocks += [f"### Frontier: `{scenario}`",
                   f"Running cost over Ipopt's ({reference}), and in brackets the measured median "
                   "compute per cycle (solve_time_us.p50), per iteration count; \"cut\": not run, "
                   f"a lower count already took more than the {CYCLE_US} us cycle.",
                   "\n".join(rows),
                   "The best running cost (over Ipopt's, and its count) a solver reaches within a "
                   "median compute per cycle:", "\n".join(levels),
                   "Measured: " + "; ".join(words) + "."]
    return blocks


def held_out_mean(rows, solver, setting):
    chosen = [r for r in rows if r["solver"] == solver and r["setting"] == setting]
    if not chosen:
        return None
    ok = all(r["status"] == "ok" for r in chosen)
    mean = (lambda k: sum(r[k] for r in chosen) / len(chosen)) if ok else (lambda k: None)
    return {"ok": ok, "rms": mean("tracking_rms_mm"), "cost": mean("running_cost"),
            "status": ", ".join(sorted({r["status"] for r in chosen}))}


def outcome_text(m):
    if m is None:
        return "—"
    if not m["ok"]:
        return f"**{m['status']}**"
    return f"{m['rms']:.2f} mm / {m['cost']:.4g}"


def tuning_blocks(doc):
    sets = ", ".join(f"`{s}`" for s in doc["set"])
    blocks = ["### Fair tuning (`python3 harness/orchestration tune configs/tuning.json`)",
              f"Tuning scenario: `{doc['base']}` with {sets}, seeds {doc['seeds']} "
              f"(plant.seed). Rule: {doc['rule']}. Chosen settings in "
              "`configs/tuned/SOLVER.json` (the frontier and the rate study run them)."]
    rows = ["| solver | grid | stable points | chosen | its mean running cost | "
            "grid's range (stable) | committed config equal |", "|---|---|---|---|---|---|---|"]
    for solver, s in doc["solvers"].items():
        grid = "; ".join(f"{k.rsplit('.', 1)[-1]} {json.dumps(v)}" for k, v in s["grid"].items())
        stable = [p for p in s["points"] if p["stable"]]
        chosen = s["points"][s["chosen"]] if s["chosen"] is not None else None
        costs = [p["mean_running_cost"] for p in stable]
        rows.append(f"| {solver} | {grid} | {len(stable)} of {len(s['points'])} | " +
                    (", ".join(f"{k.rsplit('.', 1)[-1]}={json.dumps(v)}"
                               for k, v in chosen["values"].items())
                     if chosen else "none stable: defaults") + " | " +
                    (f"{chosen['mean_running_cost']:.5g}" if chosen else "—") + " | " +
                    (f"{min(costs):.5g} to {max(costs):.5g}" if costs else "—") + " | " +
                    ("yes" if s["committed"] else "**no**: rerun with --update") + " |")
    held = doc["held_out"]
    scenarios = ", ".join(f"{name} (`{' '.join(v)}`)" for name, v in
                          doc["held_out_scenarios"].items())
    lines = ["| scenario | solver | default: rms / running cost | tuned | tuned / default cost |",
             "|---|---|---|---|---|"]
    words, changes = [], {}
    for scenario, rows_ in held.items():
        for solver in solver_order({r["solver"] for r in rows_}):
            d, t = held_out_mean(rows_, solver, "default"), held_out_mean(rows_, solver, "tuned")
            both = d and t and d["ok"] and t["ok"]
            change = f"{t['cost'] / d['cost']:.3f}" if both else "—"
            if both:
                changes.setdefault(solver, []).append(t["cost"] / d["cost"])
            lines.append(f"| {scenario} | {solver} | {outcome_text(d)} | "
                         f"{outcome_text(t) if t else 'tuned = default'} | {change} |")
            if d and t and not d["ok"] and t["ok"]:
                words.append(f"{solver} diverges at its defaults on {scenario}, not tuned")
            elif d and t and d["ok"] and not t["ok"]:
                words.append(f"**{solver} tuned diverges on {scenario}** (its default does not)")
    words += [f"{solver}'s tuned running cost is {min(c):.3f} to {max(c):.3f}x its default's on "
              f"the {len(c)} held-out scenarios where both finish" for solver, c in changes.items()]
    blocks += ["\n".join(rows),
               f"Held out: {scenarios}, with `{' '.join(doc['held_out_set'])}`, seeds "
               f"{doc['held_out_seeds']} (the mean over them), 17 s unless set.",
               "\n".join(lines)]
    if words:
        blocks.append("Measured: " + "; ".join(words) + ".")
    return blocks


def rate_of(row):
    return 1e-3 / row["rate"]["plant.timestep_s"]  # kHz


def rates(doc, refs):
    """({solver: [{khz, misses, rms_ratio, pass, status}]}, reference row)."""
    need_columns(doc, "rate", ["setting", "rate", "status", "deadline_misses", "cycles",
                               "tracking_error_mm.rms", "config.duration_s"])
    duration = next((r["config.duration_s"] for r in doc["rows"] if r["config.duration_s"]), None)
    ref = refs.get(("circle", duration))
    out = {}
    for row in doc["rows"]:
        misses = ratio(row["deadline_misses"], row["cycles"])
        rms_ratio = ratio(row["tracking_error_mm.rms"], ref and ref["tracking_error_mm.rms"])
        ok = (row["status"] == "ok" and misses is not None and misses <= MISS_FRACTION
              and rms_ratio is not None and rms_ratio <= 1 + TRACKING)
        out.setdefault(setting_label(row["setting"]), []).append(
            {"khz": rate_of(row), "status": row["status"], "misses": misses,
             "rms_ratio": rms_ratio, "pass": ok, "iterations": row["iterations_per_cycle.mean"]})
    return out, ref


def draw_rates(solvers, outdir):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    colors = solver_colors(solvers)
    for solver in solver_order(solvers):
        points = [p for p in solvers[solver] if p["status"] != "cut"]
        color = colors[solver]
        axes[0].plot([p["khz"] for p in points], [max(100 * (p["misses"] or 0), 1e-4)
                                                  for p in points], "-o", color=color,
                     label=solver)
        ok = [p for p in points if p["rms_ratio"] is not None]
        axes[1].plot([p["khz"] for p in ok], [p["rms_ratio"] for p in ok], "-o", color=color,
                     label=solver)
        bad = [p for p in points if p["status"] != "ok"]
        axes[1].plot([p["khz"] for p in bad], [p["rms_ratio"] or 1 + 4 * TRACKING for p in bad],
                     "x", color="red", ms=9, mew=2)
    axes[0].axhline(100 * MISS_FRACTION, color="gray", ls="--", lw=1)
    axes[0].set_yscale("log")
    axes[0].set_ylabel("deadline misses, % of cycles (0 drawn at 1e-4 %)")
    axes[1].axhline(1 + TRACKING, color="gray", ls="--", lw=1)
    axes[1].set_ylabel("tracking rms / Ipopt converged at 1 kHz")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xticks([1, 2, 4, 10])
        ax.set_xticklabels(["1", "2", "4", "10"])
        ax.set_xlabel("control rate (kHz), wall-clock budget, deadline = the cycle")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("Highest control rate: dashed the bounds (0.1 % misses, +5 % tracking); "
                 "red x diverged", fontsize=9)
    save(fig, os.path.join(outdir, "frontier_rate"), rect=(0, 0, 1, 0.95))


def load_text(doc):
    la = doc.get("load_average")
    if not la:
        return "no load average recorded"
    show = lambda v: ", ".join(f"{x:.2f}" for x in v)  # noqa: E731
    return f"{show(la['start'])} at the start, {show(la['end'])} at the end ({la['cores']} cores)"


def rate_blocks(solvers, ref, doc):
    khz = sorted({p["khz"] for ps in solvers.values() for p in ps})
    rows = ["| solver | " + " | ".join(f"{k:g} kHz" for k in khz) + " | highest rate |",
            "|---|" + "---|" * (len(khz) + 1)]
    words = []
    for solver in solver_order(solvers):
        by = {p["khz"]: p for p in solvers[solver]}
        cells = []
        for k in khz:
            p = by.get(k)
            if p is None or p["status"] == "cut":
                cells.append("cut" if p else "")
                continue
            misses = "—" if p["misses"] is None else f"{100 * p['misses']:.2f} %"
            rms = "—" if p["rms_ratio"] is None else f"{p['rms_ratio']:.3f}"
            it = "" if p["iterations"] is None else f", {p['iterations']:.1f} it"
            verdict = "pass" if p["pass"] else ("**fail**" if p["status"] == "ok"
                                                else f"**{p['status']}**")
            cells.append(f"{misses} / {rms}{it}: {verdict}")
        passed = [p["khz"] for p in solvers[solver] if p["pass"]]
        highest = f"{max(passed):g} kHz" if passed else "none"
        rows.append(f"| {solver} | " + " | ".join(cells) + f" | **{highest}** |")
        words.append(f"{solver} {highest}")
    duration = next(r["config.duration_s"] for r in doc["rows"] if r["config.duration_s"])
    reference = ("none finished" if ref is None else
                 f"Ipopt converged every cycle at 1 kHz, {ref['tracking_error_mm.rms']:.2f} mm")
    return ["### Highest control rate (configs/sweeps/frontier-rate.json)",
            "Each solver at its tuned setting (its iteration count the cap) in `wall_clock` mode "
            "with the deadline the cycle (plant.timestep_s 1, 0.5, 0.25, 0.1 ms; the OCP's dt and "
            f"horizon kept), {duration:g} s of the circle. A rate passes with deadline misses "
            f"≤ {100 * MISS_FRACTION:g} % of the cycles and a tracking rms ≤ {1 + TRACKING:g}x "
            f"the reference's ({reference}); a rate after one with more misses than that is cut "
            "(not run). Cells: misses / rms ratio, mean iterations per cycle. Wall-clock results depend on the machine's load: load average (1, 5, "
            f"15 min) {load_text(doc)}.",
            "\n".join(rows), "Measured highest rates: " + "; ".join(words) + "."]


def section(directory, figures=None, prefix="figures"):
    """REPORT.md's frontier blocks, or [] when the study was not run. Figures in `figures`
    (default: beside DIRECTORY) are linked as PREFIX/NAME.png."""
    figures = figures or os.path.join(os.path.dirname(os.path.normpath(directory)), "figures")

    def figure_link(stem, caption):
        exists = os.path.exists(os.path.join(figures, f"{stem}.png"))
        return [f"![{caption}]({prefix}/{stem}.png)"] if exists else []

    solvers_doc, ref_doc = table(directory, "solvers"), table(directory, "reference")
    rate_doc = table(directory, "rate")
    tuning = os.path.join(directory, "tune", "tuning.json")
    if solvers_doc is None and rate_doc is None and not os.path.exists(tuning):
        return []
    refs = references(ref_doc) if ref_doc else {}
    blocks = ["## Compute against quality, fair tuning, the highest rate (`make frontier`)",
              "Tables in `frontier/` (each sweep's `sweep.csv`, the tuning's `tuning.json`). "
              "Iteration-budget runs are deterministic; their compute per cycle is measured "
              "(two jobs at a time on the machine's cores)."]
    if solvers_doc:
        scenarios = frontier(solvers_doc, refs)
        blocks.append(f"Load average (1, 5, 15 min) over the frontier runs: "
                      f"{load_text(solvers_doc)}.")
        blocks += frontier_blocks(scenarios)
        for scenario in scenarios:
            blocks += figure_link(f"frontier_{scenario}", f"frontier: {scenario}")
    if os.path.exists(tuning):
        blocks += tuning_blocks(read_result(tuning, "tuning"))
    if rate_doc:
        solvers, ref = rates(rate_doc, refs)
        blocks += rate_blocks(solvers, ref, rate_doc)
        blocks += figure_link("frontier_rate", "highest control rate")
    return blocks


def main():
    args = study_parser(__doc__).parse_args()
    solvers_doc, ref_doc = table(args.directory, "solvers"), table(args.directory, "reference")
    rate_doc = table(args.directory, "rate")
    refs = references(ref_doc) if ref_doc else {}
    if solvers_doc:
        draw_frontier(frontier(solvers_doc, refs), args.out)
    if rate_doc:
        draw_rates(rates(rate_doc, refs)[0], args.out)
    blocks = section(args.directory, args.out, os.path.relpath(args.out, args.directory))
    if not blocks:
        fail(f"{args.directory}: no frontier, tuning or rate tables")
    path = os.path.join(args.directory, "FRONTIER.md")
    with open(path, "w") as f:
        f.write("\n\n".join(blocks) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
