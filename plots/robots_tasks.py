#!/usr/bin/python3
"""The robots-and-tasks study: a figure and REPORT.md's table.

Usage: robots_tasks.py RUN.json ... --out FIGURE_STEM

Reads metrics files of `mpcbench run` labelled `robots-tasks`
(configs/reproduce.jobs) and ignores the others. The model is the name of
the file in config.model, the task config.task.type (a trajectory also its
file's name); these lists and the solvers come from the files. Per model and
task: each solver (in reproduce, AGD and DDP) at its fixed count (the
paper's 8 and 2) and at equal compute (budget mode equal_compute, whose
calibrated count the table gives). The figure draws the tracking rms of
every run per model and task.
report.py calls section() for the text.
"""
import argparse
import os

from common import fail, plt, read_result, save, solver_colors, solver_order

LABEL = "robots-tasks"


def model_name(m):
    return os.path.basename(m["config"]["model"]).rsplit(".", 1)[0]


def task_name(m):
    task = m["config"]["task"]
    if task["type"] == "trajectory":
        return f"trajectory ({os.path.basename(task['file'])})"
    return task["type"]


def collect(runs):
    """{(model, task): {(solver, 'fixed' or 'equal'): metrics}} of the labelled runs."""
    cells = {}
    for m in runs:
        if m["config"].get("label") != LABEL:
            continue
        which = "equal" if m["budget"]["mode"] == "equal_compute" else "fixed"
        key = (m["solver"], which)
        cell = cells.setdefault((model_name(m), task_name(m)), {})
        if key in cell:
            fail(f"two {m['solver']} {which} runs of {model_name(m)} on {task_name(m)}")
        cell[key] = m
    return cells


def _rms(m):
    if m is None:
        return "—"
    rms = m["tracking_error_mm"]["rms"]
    text = "—" if rms is None else f"{rms:.4g}"
    return text if m["status"] == "ok" else f"{text} ({m['status']})"


def _cost(m):
    if m is None or m["running_cost"]["mean"] is None:
        return "—"
    return f"{m['running_cost']['mean']:.4g}"


def _count(m):
    return "—" if m is None else str(m["budget"]["iterations"])


def solvers_of(cells):
    """The solvers of the study's runs, in solver_order."""
    return solver_order(s for cell in cells.values() for s, _ in cell)


def table(cells):
    """The markdown table, a row per model and task in the files' order (sorted), per
    solver its fixed-count rms and cost, then its equal-compute count and rms."""
    solvers = solvers_of(cells)
    fixed = {s: None for s in solvers}
    for cell in cells.values():
        for s in solvers:
            m = cell.get((s, "fixed"))
            if m is not None and fixed[s] is None:
                fixed[s] = m["budget"]["iterations"]
    # The equal-compute columns: the group's title on its first solver only.
    header = (["model", "task"] + [f"rms mm, {s} {fixed[s]}" for s in solvers]
              + [f"running cost, {s} {fixed[s]}" for s in solvers]
              + [("equal compute: " if i == 0 else "") + f"{s} it" for i, s in enumerate(solvers)]
              + [("rms mm, " if i == 0 else "") + s for i, s in enumerate(solvers)])
    rows = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for (model, task), cell in sorted(cells.items()):
        g = lambda s, w: cell.get((s, w))  # noqa: E731
        values = ([model, task] + [_rms(g(s, "fixed")) for s in solvers]
                  + [_cost(g(s, "fixed")) for s in solvers]
                  + [_count(g(s, "equal")) for s in solvers]
                  + [_rms(g(s, "equal")) for s in solvers])
        rows.append("| " + " | ".join(values) + " |")
    return "\n".join(rows)


def section(runs, figures_dir):
    """REPORT.md's blocks for the study, or [] without its runs; the figure
    linked when figures_dir holds it."""
    cells = collect(runs)
    if not cells:
        return []
    one = next(iter(next(iter(cells.values())).values()))
    window = one["scored_window_s"]
    return ["## Robots and tasks",
            "Each model on each task of its defaults file (problems/models/NAME.json; "
            "configs/README.md, \"Tasks\" and \"Model defaults\"), "
            f"{one['config']['duration_s']:g} s runs scored from {window[0]:g} to {window[1]:g} s "
            "(the task starts at 2 s): tracking rms and the mean running cost at the paper's "
            "counts, and the counts that equal compute calibrated for a 1000 us cycle with those "
            "runs' rms. The trajectory file's orientations are tracked by the orientation term "
            "(ocp.weights.ee_orientation 1 in those jobs). "
            "Status other than ok is given in brackets.",
            table(cells)] + (
                ["![robots and tasks](figures/robots_tasks.png)"]
                if os.path.exists(os.path.join(figures_dir, "robots_tasks.png")) else [])


def plot(cells, out):
    keys = sorted(cells)
    solvers = solvers_of(cells)
    colors = solver_colors(solvers)
    variants = [(s, w) for w in ("fixed", "equal") for s in solvers]
    fig, ax = plt.subplots(figsize=(max(6, 0.9 * len(keys) + 2), 4))
    width = 0.8 / len(variants)
    for i, (s, w) in enumerate(variants):
        xs, ys = [], []
        for k, key in enumerate(keys):
            m = cells[key].get((s, w))
            if m is not None and m["tracking_error_mm"]["rms"] is not None:
                xs.append(k + (i - (len(variants) - 1) / 2) * width)
                ys.append(m["tracking_error_mm"]["rms"])
        label = f"{s} {'equal compute' if w == 'equal' else 'paper count'}"
        ax.bar(xs, ys, width, label=label, color=colors[s], alpha=1.0 if w == "fixed" else 0.5)
    ax.set_xticks(range(len(keys)))
    ax.set_xticklabels([f"{m}\n{t.replace(' (', chr(10) + '(')}" for m, t in keys], fontsize=7)
    ax.set_ylabel("tracking rms (mm)")
    ax.legend(fontsize=8)
    save(fig, out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="metrics files (RUN.json)")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    cells = collect(read_result(p, "run") for p in args.runs)
    if not cells:
        fail(f"none of the {len(args.runs)} files is a run labelled {LABEL}")
    plot(cells, args.out)


if __name__ == "__main__":
    main()
