#!/usr/bin/python3
"""Figure 5: tracking error and solve time per solver, paper budgets beside equal compute.

Usage: solver_bars.py RUN.json [...] --scenario NAME --out OUT_STEM
Each RUN.json is a metrics file of `mpcbench run`; the figure takes every
unlabelled run of the scenario (labelled runs are variants), whatever its
solver: a fixed iteration count is the paper budget, equal_compute the
equal-compute bar, the reference solver (its solver_roles; Ipopt, solved to convergence every cycle,
drawn as a line on the tracking panel). Solve times are medians (robust to
the odd preempted solve). Bars are labelled with the iterations per cycle;
a diverged run's bar is marked with the time it diverged (its metrics cover
the cycles before).
"""
import argparse

from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from common import fail, is_reference, plt, read_result, save, solver_colors, solver_order


def classify(paths, scenario):
    """({solver: paper-budget run}, {solver: equal-compute run}, the Ipopt run or None)."""
    paper, equal, reference = {}, {}, None
    for path in paths:
        m = read_result(path, "run")
        if m["scenario"] != scenario or m["config"].get("label"):
            continue
        if is_reference(m):
            reference = m
        elif m["budget"]["mode"] == "equal_compute":
            equal[m["solver"]] = m
        elif m["budget"]["mode"] == "iterations":
            paper[m["solver"]] = m
    if not paper and not equal:
        fail(f"no unlabelled run of scenario {scenario} among the files given")
    return paper, equal, reference


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--scenario", required=True)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    paper, equal, ref = classify(args.runs, args.scenario)
    solvers = solver_order(list(paper) + list(equal))

    colors = solver_colors(solvers)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    width = 0.38
    budgets = ((-width / 2, paper, "paper budget", None),
               (width / 2, equal, "equal compute (1 ms)", "//"))
    for offset, runs, _, hatch in budgets:
        for solver in (s for s in solvers if s in runs):
            m = runs[solver]
            x = solvers.index(solver) + offset
            style = dict(color=colors[solver], hatch=hatch, edgecolor="white")
            values = (m["tracking_error_mm"]["rms"], m["solve_time_us"]["p50"])
            for ax, value in zip(axes, values):
                if value is None:
                    continue
                ax.bar(x, value, width, **style)
                note = f"{m['iterations_per_cycle']['mean']:.0f} it"
                if m["status"] != "ok":
                    t = m["diverged_at_cycle"] * m["plant_timestep_s"]
                    note += f"\ndiverged\nat {t:.1f} s"
                ax.annotate(note, (x, value), ha="center", va="bottom", fontsize=7)
    handles = [Patch(facecolor="gray", hatch=hatch, edgecolor="white", label=label)
               for _, runs, label, hatch in budgets if runs]
    if ref is not None:
        rms = ref["tracking_error_mm"]["rms"]
        axes[0].axhline(rms, color="black", lw=0.8, ls="--")
        handles.append(Line2D([], [], color="black", lw=0.8, ls="--",
                              label=f"{ref['solver']} converged every cycle ({rms:.1f} mm)"))
    axes[1].axhline(1000, color="red", lw=0.8, ls=":")
    axes[0].set_yscale("log")
    top = max(m["tracking_error_mm"]["rms"] or 0 for runs in (paper, equal) for m in runs.values())
    axes[0].set_ylim(10, 4 * top)
    axes[0].set_ylabel("tracking error rms (mm, log scale)")
    axes[1].set_ylabel("solve time per cycle, median (us)")
    axes[0].set_title("Circle tracking error, scored window")
    axes[1].set_title("Solve time (the 1 ms cycle dotted red)")
    for ax in axes:
        ax.set_xticks(range(len(solvers)))
        ax.set_xticklabels(solvers)
        ax.set_xlabel("solver")
        ax.grid(True, axis="y", which="both", alpha=0.3)
    axes[1].margins(y=0.25)
    fig.legend(handles=handles, fontsize=8, loc="upper center", ncol=len(handles))
    save(fig, args.out, rect=(0, 0, 1, 0.93))


if __name__ == "__main__":
    main()
