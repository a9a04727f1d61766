#!/usr/bin/python3
"""Figure 1: the end-effector path in space under the pushes, front and side views.

Usage: path_under_pushes.py LABEL=RUN.csv [LABEL=RUN.csv ...] --out OUT_STEM
The path is drawn thick while a push acts; each push is numbered where it
starts, and listed (time, force) under the plot, as read from the CSV.
"""
from common import fail, labelled_csvs, plt, runs_parser, save, solver_color

COLUMNS = [f"{kind}_{axis}_m" for kind in ("ee", "target") for axis in "xyz"] + \
    ["force_x_n", "force_y_n", "force_z_n"]
VIEWS = (("y", "z", "front view: the circle's plane (y-z)"),
         ("x", "z", "side view (x-z)"))


def pushes(ts):
    """[(first row, last row, force)] of the runs of rows with one non-zero force."""
    found = []
    forces = list(zip(ts["force_x_n"], ts["force_y_n"], ts["force_z_n"]))
    for i, force in enumerate(forces):
        if any(force):
            if found and found[-1][1] == i - 1 and found[-1][2] == force:
                found[-1][1] = i
            else:
                found.append([i, i, force])
    return found


def main():
    parser = runs_parser(__doc__)
    args = parser.parse_args()
    runs = labelled_csvs(args.runs, COLUMNS)
    schedule = pushes(runs[0][1])
    if not schedule:
        fail(f"{args.runs[0]}: no push in the run")

    fig, axes = plt.subplots(1, 2, figsize=(12, 6.2))
    for ax, (h, v, title) in zip(axes, VIEWS):
        ts = runs[0][1]
        ax.plot(ts[f"target_{h}_m"], ts[f"target_{v}_m"], "k--", lw=1, label="target circle")
        for label, ts in runs:
            color = solver_color(label)
            ax.plot(ts[f"ee_{h}_m"], ts[f"ee_{v}_m"], lw=0.7, color=color, label=label)
            for n, (first, last, _) in enumerate(pushes(ts), 1):
                ax.plot(ts[f"ee_{h}_m"][first:last + 1], ts[f"ee_{v}_m"][first:last + 1], lw=3,
                        color=color, alpha=0.6, label=f"{label} while pushed" if n == 1 else None)
                ax.annotate(str(n), (ts[f"ee_{h}_m"][first], ts[f"ee_{v}_m"][first]), fontsize=8,
                            ha="center", va="center", color="white", weight="bold",
                            bbox=dict(boxstyle="circle,pad=0.2", fc=color, ec="none"))
        ax.set_xlabel(f"{h} (m)")
        ax.set_ylabel(f"{v} (m)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
        ax.set_title(title, fontsize=10)
    axes[0].legend(loc="upper right", fontsize=8)
    ts = runs[0][1]
    listing = "   ".join(
        f"push {n}: t = {ts['t_s'][first]:g}-{ts['t_s'][last]:.3g} s, "
        f"F = ({force[0]:g}, {force[1]:g}, {force[2]:g}) N"
        for n, (first, last, force) in enumerate(schedule, 1))
    fig.suptitle("End-effector path under pushes on link7 (base frame; numbers mark where each push starts)")
    fig.text(0.5, 0.01, listing, ha="center", fontsize=8)
    save(fig, args.out, rect=(0, 0.03, 1, 1))


if __name__ == "__main__":
    main()
