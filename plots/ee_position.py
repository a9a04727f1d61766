#!/usr/bin/python3
"""Figure 3: end-effector x, y, z against time, with the target.

Usage: ee_position.py LABEL=RUN.csv [...] --out OUT_STEM
The target is the first run's. A run labelled ipopt (solved to convergence
every cycle: the ideal reference) is drawn wide and pale, under the others.
"""
from common import labelled_csvs, plt, runs_parser, save, solver_color

COLUMNS = [f"{kind}_{axis}_m" for kind in ("ee", "target") for axis in "xyz"]


def main():
    parser = runs_parser(__doc__)
    args = parser.parse_args()
    runs = labelled_csvs(args.runs, COLUMNS)

    fig, axes = plt.subplots(3, 1, figsize=(10, 7.5), sharex=True)
    for ax, axis in zip(axes, "xyz"):
        ts = runs[0][1]
        ax.plot(ts["t_s"], ts[f"target_{axis}_m"], "k--", lw=1, label="target")
        for label, ts in runs:
            if label == "ipopt":
                style = dict(lw=4, alpha=0.3, color="black", zorder=1,
                             label="ipopt (converged every cycle)")
            else:
                style = dict(lw=0.9, color=solver_color(label), zorder=2, label=label)
            ax.plot(ts["t_s"], ts[f"ee_{axis}_m"], **style)
        ax.set_ylabel(f"{axis} (m)")
        ax.grid(True, alpha=0.3)
    axes[0].legend(ncol=len(runs) + 1, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, 1.3))
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("End-effector position on the circle task (base frame)")
    save(fig, args.out)


if __name__ == "__main__":
    main()
