#!/usr/bin/python3
"""Figure: the constrained scenarios, the end-effector path against its planes and the limited joint.

Usage: constraints_paths.py RUN.json [...] --out OUT_STEM
Each RUN.json is a metrics file of `mpcbench run` with `constraints` (its
time series beside it). Left, the runs with end-effector half-spaces: the
path in the circle's y-z plane after the task's start, the target circle
dashed, every plane whose normal lies in that plane (n_x = 0) as a grey
line. Right, the runs with joint position bounds: the joint that comes
closest to (or goes furthest past) its bounds, against time, with the
bounds. Solvers, budgets and constraints come from the result files.
"""
import argparse
import math
import os

from common import (fail, is_reference, plt, read_csv, read_result, save, solver_color,
                    solver_label, solver_order, solver_params)


def label(m):
    b = m["budget"]
    if is_reference(m):
        return f"{m['solver']} (converged every cycle)"
    if b["mode"] == "equal_compute":
        return f"{solver_label(m)} (equal compute, {b['iterations']} it)"
    return f"{solver_label(m)} ({b['iterations']} it)"


def style(m):
    if is_reference(m):
        return dict(lw=4, alpha=0.3, color="black", zorder=1)
    dashed = m["budget"]["mode"] == "equal_compute"
    dotted = solver_params(m).get("reset_multipliers", False)
    return dict(lw=0.9, color=solver_color(m["solver"]), ls=":" if dotted else "--" if dashed else "-",
                zorder=2)


def load(paths):
    runs = []
    for path in paths:
        m = read_result(path, "run")
        if "constraints" not in m:
            continue
        csv = os.path.join(os.path.dirname(path), m["time_series"])
        runs.append((m, read_csv(csv)))
    if not runs:
        fail("no run with constraints among the files given")
    order = solver_order(m["solver"] for m, _ in runs)
    return sorted(runs, key=lambda r: (order.index(r[0]["solver"]), r[0]["budget"]["mode"],
                                       solver_label(r[0])))


def wall_panel(ax, runs):
    m0 = runs[0][0]
    task = m0["config"]["task"]
    c, r = task["center_m"], task["radius_m"]
    angles = [2 * math.pi * i / 200 for i in range(201)]
    ax.plot([c[1] + r * math.sin(a) for a in angles], [c[2] + r * (1 - math.cos(a)) for a in angles],
            "k--", lw=1, label="target circle")
    for plane in m0["config"]["constraints"]["ee_half_spaces"]:
        n, off = plane["normal"], plane["offset_m"]
        if abs(n[0]) > 1e-9:
            continue
        # n_y y + n_z z = c across the view.
        ys = [c[1] - 1.5 * r, c[1] + 1.5 * r]
        if abs(n[2]) > 1e-9:
            ax.plot(ys, [(off - n[1] * y) / n[2] for y in ys], color="grey", lw=3, alpha=0.6,
                    label=f"plane {n} . p = {off:g}")
        else:
            ax.axvline(off / n[1], color="grey", lw=3, alpha=0.6, label=f"plane {n} . p = {off:g}")
    for m, ts in runs:
        start = m["config"]["task"]["start_s"]
        keep = [i for i, t in enumerate(ts["t_s"]) if t >= start]
        ax.plot([ts["ee_y_m"][i] for i in keep], [ts["ee_z_m"][i] for i in keep], label=label(m),
                **style(m))
    ax.set_xlabel("y (m)")
    ax.set_ylabel("z (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("end-effector path from the circle's start")
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)


def tightest_joint(runs):
    """The joint index whose largest excursion towards its bounds, over every run, is largest."""
    jp = runs[0][0]["config"]["constraints"]["joint_position"]
    best, best_j = -math.inf, 0
    for j, (lo, hi) in enumerate(zip(jp["lower_rad"], jp["upper_rad"])):
        for _, ts in runs:
            q = ts[f"q_{j}_rad"]
            closest = max(max(v - hi for v in q), max(lo - v for v in q))
            if closest > best:
                best, best_j = closest, j
    return best_j


def joint_panel(ax, runs):
    j = tightest_joint(runs)
    jp = runs[0][0]["config"]["constraints"]["joint_position"]
    for bound in (jp["lower_rad"][j], jp["upper_rad"][j]):
        ax.axhline(bound, color="grey", lw=3, alpha=0.6)
    for m, ts in runs:
        ax.plot(ts["t_s"], ts[f"q_{j}_rad"], label=label(m), **style(m))
    lo, hi = jp["lower_rad"][j], jp["upper_rad"][j]
    qs = [v for _, ts in runs for v in ts[f"q_{j}_rad"]]
    near = [b for b in (lo, hi) if min(qs) - 0.2 <= b <= max(qs) + 0.2]
    ax.set_ylim(min(qs + near) - 0.05, max(qs + near) + 0.05)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"q_{j} (rad)")
    ax.set_title(f"joint {j} against its bounds [{lo:.4g}, {hi:.4g}] rad (grey)")
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="RUN.json")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    runs = load(args.runs)
    walls = [r for r in runs if r[0]["config"]["constraints"]["ee_half_spaces"]]
    joints = [r for r in runs if r[0]["config"]["constraints"]["joint_position"]["enabled"]]
    panels = [(wall_panel, walls)] * bool(walls) + [(joint_panel, joints)] * bool(joints)
    if not panels:
        fail("no run with end-effector half-spaces or joint position bounds")
    fig, axes = plt.subplots(1, len(panels), figsize=(6.5 * len(panels), 5.5), squeeze=False)
    for ax, (draw, chosen) in zip(axes[0], panels):
        draw(ax, chosen)
    fig.suptitle("Constrained scenarios")
    save(fig, args.out)


if __name__ == "__main__":
    main()
