#!/usr/bin/python3
"""Figure 3: end-effector x, y, z against time, with the target.

Usage: ee_position.py LABEL=RUN.csv [...] --out OUT_STEM
The target is the first run's. A run of the reference solver (its metrics
file beside the CSV says so in solver_roles: Ipopt solved to convergence
every cycle) is drawn wide and pale, under the others.
"""
from common import labelled_csvs, plt, roles_beside, runs_parser, save, solver_colors

COLUMNS = [f"{kind}_{axis}_m" for kind in ("ee", "target") for axis in "xyz"]


def main():
    parser = runs_parser(__doc__)
    args = parser.parse_args()
    runs = labelled_csvs(args.runs, COLUMNS)
    references = {spec.partition("=")[0] for spec in args.runs
                  if "reference" in roles_beside(spec.partition("=")[2])}
    colors = solver_colors(label for label, _ in runs)

    fig, axes = plt.subplots(3, 1, figsize=(10, 7.5), sharex=True)
    for ax, axis in zip(axes, "xyz"):
        ts = runs[0][1]
        ax.plot(ts["t_s"], ts[f"target_{axis}_m"], "k--", lw=1, label="target")
        for label, ts in runs:
            if label in references:
                style = dict(lw=4, alpha=0.3, color="black", zorder=1,
                             label=f"{label} (converged every cycle)")
            else:
                style = dict(lw=0.9, color=colors[label], zorder=2, label=label)
            ax.plot(ts["t_s"], ts[f"ee_{axis}_m"], **style)
        ax.set_ylabel(f"{axis} (m)")
        ax.grid(True, alpha=0.3)
    axes[0].legend(ncol=len(runs) + 1, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, 1.3))
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("End-effector position on the circle task (base frame)")
    save(fig, args.out)


if __name__ == "__main__":
    main()
