#!/usr/bin/python3
"""Figure 5: tracking error and solve time per solver, paper budgets beside equal compute.

Usage: solver_bars.py --paper RUN.json [...] --equal RUN.json [...] --out OUT_STEM
Each RUN.json is a metrics file of `mpcbench run`.
"""
import argparse

from common import plt, read_json, save


def by_solver(paths):
    return {m["solver"]: m for m in (read_json(p) for p in paths)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--paper", nargs="+", required=True)
    parser.add_argument("--equal", nargs="*", default=[])
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    paper, equal = by_solver(args.paper), by_solver(args.equal)
    solvers = list(paper) + [s for s in equal if s not in paper]

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    width = 0.38
    for offset, runs, label in ((-width / 2, paper, "paper budget"),
                                (width / 2, equal, "equal compute (1 ms)")):
        if not runs:
            continue
        xs = [i + offset for i, s in enumerate(solvers) if s in runs]
        rms = [runs[s]["tracking_error_mm"]["rms"] for s in solvers if s in runs]
        solve = [runs[s]["solve_time_us"]["mean"] for s in solvers if s in runs]
        its = [runs[s]["iterations_per_cycle"]["mean"] for s in solvers if s in runs]
        axes[0].bar(xs, rms, width, label=label)
        bars = axes[1].bar(xs, solve, width, label=label)
        for bar, n in zip(bars, its):
            axes[1].annotate(f"{n:.0f} it", (bar.get_x() + bar.get_width() / 2, bar.get_height()),
                             ha="center", va="bottom", fontsize=7)
    for ax, ylabel in zip(axes, ("tracking error rms (mm)", "solve time per cycle, mean (us)")):
        ax.set_xticks(range(len(solvers)))
        ax.set_xticklabels(solvers)
        ax.set_ylabel(ylabel)
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend(fontsize=8)
    axes[1].axhline(1000, color="red", lw=0.8, ls=":")
    axes[0].set_title("Circle tracking error")
    axes[1].set_title("Solve time (1 ms cycle dotted)")
    save(fig, args.out)


if __name__ == "__main__":
    main()
