#!/usr/bin/python3
"""Figure 3: end-effector x, y, z against time, with the target.

Usage: ee_position.py LABEL=RUN.csv [...] --out OUT_STEM
"""
import argparse

from common import SOLVER_COLORS, plt, read_csv, save


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="LABEL=PATH.csv")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()

    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for n, spec in enumerate(args.runs):
        label, path = spec.split("=", 1)
        ts = read_csv(path)
        for ax, axis in zip(axes, "xyz"):
            if n == 0:
                ax.plot(ts["t_s"], ts[f"target_{axis}_m"], "k--", lw=1, label="target")
            ax.plot(ts["t_s"], ts[f"ee_{axis}_m"], lw=0.9, color=SOLVER_COLORS.get(label),
                    label=label)
            ax.set_ylabel(f"{axis} (m)")
            ax.grid(True, alpha=0.3)
    axes[0].legend(ncol=4, fontsize=8)
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title("End-effector position")
    save(fig, args.out)


if __name__ == "__main__":
    main()
