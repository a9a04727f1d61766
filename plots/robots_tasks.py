#!/usr/bin/python3
"""The robots-and-tasks study: a figure and REPORT.md's table.

Usage: robots_tasks.py RUN.json ... --out FIGURE_STEM

Reads metrics files of `mpcbench run` labelled `robots-tasks`
(configs/reproduce.jobs) and ignores the others. The model is the name of
the file in config.model, the task config.task.type (a trajectory also its
file's name); both lists come from the files. Per model and task: AGD and
DDP at their fixed counts (the paper's 8 and 2) and at equal compute
(budget mode equal_compute, whose calibrated count the table gives). The
figure draws the tracking rms of the four runs per model and task.
report.py calls section() for the text.
"""
import argparse
import os

from common import fail, plt, read_json, save, solver_color

LABEL = "robots-tasks"
SOLVERS = ("agd", "ddp")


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


def table(cells):
    """The markdown table, a row per model and task in the files' order (sorted)."""
    fixed = {s: None for s in SOLVERS}
    for cell in cells.values():
        for s in SOLVERS:
            m = cell.get((s, "fixed"))
            if m is not None and fixed[s] is None:
                fixed[s] = m["budget"]["iterations"]
    header = ("| model | task | rms mm, agd {a} | rms mm, ddp {d} | running cost, agd {a} "
              "| running cost, ddp {d} | equal compute: agd it | ddp it | rms mm, agd | ddp |"
              ).format(a=fixed["agd"], d=fixed["ddp"])
    rows = [header, "|---|---|---|---|---|---|---|---|---|---|"]
    for (model, task), cell in sorted(cells.items()):
        g = lambda s, w: cell.get((s, w))  # noqa: E731
        rows.append(f"| {model} | {task} | {_rms(g('agd', 'fixed'))} | {_rms(g('ddp', 'fixed'))} "
                    f"| {_cost(g('agd', 'fixed'))} | {_cost(g('ddp', 'fixed'))} "
                    f"| {_count(g('agd', 'equal'))} | {_count(g('ddp', 'equal'))} "
                    f"| {_rms(g('agd', 'equal'))} | {_rms(g('ddp', 'equal'))} |")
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
    variants = [(s, w) for w in ("fixed", "equal") for s in SOLVERS]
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
        ax.bar(xs, ys, width, label=label, color=solver_color(s), alpha=1.0 if w == "fixed" else 0.5)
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
    cells = collect(read_json(p) for p in args.runs)
    if not cells:
        fail(f"none of the {len(args.runs)} files is a run labelled {LABEL}")
    plot(cells, args.out)


if __name__ == "__main__":
    main()
