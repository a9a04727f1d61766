#!/usr/bin/python3
"""Figure 2: the running cost at each control cycle over the scored window.

Usage: running_cost.py LABEL=RUN.csv [...] --from 2 --to 17 --out OUT_STEM
Top: each run's running cost l(x, u) on the measured state and applied
torque (window mean in the legend). Bottom: each run minus the first one.
"""
from common import fail, labelled_csvs, plt, runs_parser, save, solver_color


def main():
    parser = runs_parser(__doc__)
    parser.add_argument("--from", dest="t_from", type=float, default=2.0)
    parser.add_argument("--to", dest="t_to", type=float, default=17.0)
    args = parser.parse_args()

    windows = []
    for label, ts in labelled_csvs(args.runs, ["running_cost"]):
        rows = [i for i, t in enumerate(ts["t_s"]) if args.t_from <= t < args.t_to]
        if not rows:
            fail(f"{label}: no cycle in the window [{args.t_from}, {args.t_to}) s")
        windows.append((label, [ts["t_s"][i] for i in rows], [ts["running_cost"][i] for i in rows]))

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6), sharex=True,
                                      gridspec_kw={"height_ratios": [2, 1]})
    first_label, _, first_cost = windows[0]
    for label, t, cost in windows:
        color = solver_color(label)
        top.plot(t, cost, lw=0.9, color=color, label=f"{label} (mean {sum(cost) / len(cost):.4g})")
        if label != first_label:
            if len(cost) != len(first_cost):
                fail(f"{label} and {first_label} cover different cycles")
            bottom.plot(t, [c - c0 for c, c0 in zip(cost, first_cost)], lw=0.9, color=color,
                        label=f"{label} - {first_label}")
    top.set_ylim(top=1.2 * max(max(cost) for _, _, cost in windows))
    top.set_ylabel("running cost l(x, u)\n(not scaled by dt)")
    top.set_title(f"Running cost of the MPC, circle task, {args.t_from:g} to {args.t_to:g} s")
    bottom.axhline(0, color="k", lw=0.6)
    bottom.set_ylabel("difference")
    bottom.set_xlabel("time (s)")
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="upper center", ncol=len(windows))
    save(fig, args.out)


if __name__ == "__main__":
    main()
