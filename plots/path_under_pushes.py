#!/usr/bin/python3
"""Figure 1: the end-effector path in the circle's y-z plane under pushes.

Usage: path_under_pushes.py LABEL=RUN.csv [LABEL=RUN.csv ...] --out OUT_STEM
Samples where an external force acts are drawn thick, one colour per run.
"""
import argparse

from common import SOLVER_COLORS, plt, read_csv, save


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="LABEL=PATH.csv")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()

    fig, ax = plt.subplots(figsize=(6.5, 6))
    target_drawn = False
    for spec in args.runs:
        label, path = spec.split("=", 1)
        ts = read_csv(path)
        color = SOLVER_COLORS.get(label, None)
        if not target_drawn:
            ax.plot(ts["target_y_m"], ts["target_z_m"], "k--", lw=1, label="target circle")
            target_drawn = True
        ax.plot(ts["ee_y_m"], ts["ee_z_m"], lw=0.8, color=color, label=f"{label} end effector")
        pushed = [i for i, (fx, fy, fz) in
                  enumerate(zip(ts["force_x_n"], ts["force_y_n"], ts["force_z_n"]))
                  if fx * fx + fy * fy + fz * fz > 0]
        ax.scatter([ts["ee_y_m"][i] for i in pushed], [ts["ee_z_m"][i] for i in pushed], s=3,
                   color=color, alpha=0.6, label=f"{label} while pushed")
    ax.set_xlabel("y (m)")
    ax.set_ylabel("z (m)")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("End-effector path under pushes (base frame)")
    save(fig, args.out)


if __name__ == "__main__":
    main()
