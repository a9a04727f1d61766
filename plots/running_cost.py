#!/usr/bin/python3
"""Figure 2: the running cost at each control cycle over the scored window.

Usage: running_cost.py LABEL=RUN.csv [...] --from 2 --to 17 --out OUT_STEM
"""
import argparse

from common import SOLVER_COLORS, plt, read_csv, save


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="LABEL=PATH.csv")
    parser.add_argument("--from", dest="t_from", type=float, default=2.0)
    parser.add_argument("--to", dest="t_to", type=float, default=17.0)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()

    fig, ax = plt.subplots(figsize=(9, 4))
    for spec in args.runs:
        label, path = spec.split("=", 1)
        ts = read_csv(path)
        window = [i for i, t in enumerate(ts["t_s"]) if args.t_from <= t <= args.t_to]
        ax.plot([ts["t_s"][i] for i in window], [ts["running_cost"][i] for i in window], lw=0.8,
                color=SOLVER_COLORS.get(label), label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("running cost l(x, u) (unscaled by dt)")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax.set_title("Running cost of the MPC over the scored window")
    save(fig, args.out)


if __name__ == "__main__":
    main()
