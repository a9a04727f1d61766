#!/usr/bin/python3
"""The robustness studies (`make robustness`): a figure per study and REPORT.md's section.

Usage: robustness.py ROBUSTNESS_DIR --out FIGURES_DIR

Reads ROBUSTNESS_DIR/NAME/sweep.json (harness/orchestration/sweep.py's tables):
each row one run, its axis values, status and metrics. Per study it draws the
tracking rms against the studied axis, a line per solver setting (diverged
runs marked, not dropped), into FIGURES_DIR/robustness_NAME.png. report.py
calls section() for the text.
"""
import glob
import os

from common import fail, plt, read_result, save, solver_color, study_parser

DOUBLED = 2.0  # the finding: where a solver's rms first reaches twice its baseline's


def _solver_label(value):
    """'agd 8 it' or 'ddp equal compute' from a solver axis value (a bundle of --sets)."""
    if not isinstance(value, dict):
        return str(value)
    name = value.get("solver.name", "?")
    if value.get("solver.budget.mode") == "equal_compute":
        return f"{name} equal compute"
    return f"{name} {value.get('solver.budget.iterations', '?')} it"


def _value_label(value):
    if isinstance(value, dict):
        return ", ".join(f"{k.rsplit('.', 1)[-1]}={v}" for k, v in value.items())
    return str(value)


def load(directory):
    """[(study name, studied axis, [values], {solver label: [[rows, one per seed] per value]})]."""
    studies = []
    for path in sorted(glob.glob(os.path.join(directory, "*", "sweep.json"))):
        doc = read_result(path, "sweep")
        columns = doc["columns"]
        if "run" not in columns or "status" not in columns:
            fail(f"{path}: not a collected sweep table (no run or status column)")
        axes = columns[columns.index("run") + 1:columns.index("status")]
        studied = [a for a in axes if a not in ("solver", "plant.seed")]
        if "solver" not in axes or len(studied) != 1:
            fail(f"{path}: a robustness study needs the axis 'solver' and one other")
        axis = studied[0]
        values, lines = [], {}
        for row in doc["rows"]:
            label = _value_label(row[axis])
            if label not in values:
                values.append(label)
        for row in doc["rows"]:
            solver = _solver_label(row["solver"])
            cells = lines.setdefault(solver, [[] for _ in values])
            cells[values.index(_value_label(row[axis]))].append(row)
        studies.append((os.path.basename(os.path.dirname(path)), axis, values, lines))
    return studies


def _rms(rows):
    """The mean rms over a cell's seeds, or None when a run has none (it diverged before the
    scored window)."""
    values = [r.get("tracking_error_mm.rms") for r in rows]
    if not values or None in values:
        return None
    return sum(values) / len(values)


def _diverged(rows):
    return any(r["status"] != "ok" for r in rows)


def draw(studies, outdir):
    for name, axis, values, lines in studies:
        fig, ax = plt.subplots(figsize=(7, 4))
        for solver, rows in lines.items():
            color = solver_color(solver.split()[0])
            style = "--" if "equal" in solver else "-"
            xs = [i for i, r in enumerate(rows) if _rms(r) is not None]
            ax.plot(xs, [_rms(rows[i]) for i in xs], style, marker="o", color=color, label=solver)
            bad = [i for i in xs if _diverged(rows[i])]
            ax.plot(bad, [_rms(rows[i]) for i in bad], "x", color="red", ms=10)
        ax.set_xticks(range(len(values)))
        ax.set_xticklabels(values, rotation=20, fontsize=8)
        ax.set_xlabel(axis)
        ax.set_ylabel("tracking error rms (mm)")
        ax.set_title(f"Robustness: {name} (red x: diverged)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, os.path.join(outdir, f"robustness_{name}"))


def finding(values, rows):
    """One solver's measured finding in words."""
    base = _rms(rows[0])
    if base is None:
        return "no baseline run"
    diverged = [values[i] for i, r in enumerate(rows) if _diverged(r)]
    doubled = next((values[i] for i, r in enumerate(rows)
                    if _rms(r) is not None and _rms(r) >= DOUBLED * base), None)
    worst = max(range(len(rows)), key=lambda i: _rms(rows[i]) or 0)
    text = (f"{base:.1f} mm at {values[0]}, {_rms(rows[worst]):.1f} mm at worst ({values[worst]}, "
            f"{_rms(rows[worst]) / base:.2f}x); ")
    text += (f"doubles at {doubled}" if doubled is not None
             else f"does not double within the range")
    if diverged:
        text += f"; diverged at {', '.join(diverged)}"
    return text


def section(directory):
    """REPORT.md's robustness blocks, or [] when there are no studies."""
    if not os.path.isdir(directory):
        return []
    studies = load(directory)
    if not studies:
        return []
    blocks = ["## Robustness (`make robustness`)",
              "Each study is a sweep (configs/sweeps/NAME.json; tables in "
              "`robustness/NAME/sweep.csv`): the circle with one plant perturbation varied. "
              "Tracking rms in mm per solver setting (the mean over the seeds where a study has "
              "several); a diverged run is marked, not dropped. "
              "Equal-compute runs' counts depend on the machine's load."]
    for name, axis, values, lines in studies:
        rows = ["| " + axis + " | " + " | ".join(lines) + " |", "|---|" + "---|" * len(lines)]
        for i, value in enumerate(values):
            cells = []
            for solver_rows in lines.values():
                r = solver_rows[i]
                if not r:
                    cells.append("—")
                else:
                    rms = "—" if _rms(r) is None else f"{_rms(r):.1f}"
                    cells.append(f"{rms} (diverged)" if _diverged(r) else rms)
            rows.append(f"| {value} | " + " | ".join(cells) + " |")
        words = "; ".join(f"**{solver}**: {finding(values, solver_rows)}"
                          for solver, solver_rows in lines.items())
        blocks += [f"### {name}", "\n".join(rows), f"Measured: {words}."]
        figure = os.path.join(os.path.dirname(os.path.normpath(directory)), "figures",
                              f"robustness_{name}.png")
        if os.path.exists(figure):
            blocks.append(f"![robustness: {name}](figures/robustness_{name}.png)")
    return blocks


def main():
    args = study_parser(__doc__).parse_args()
    draw(load(args.directory), args.out)


if __name__ == "__main__":
    main()
