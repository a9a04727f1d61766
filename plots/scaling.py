#!/usr/bin/python3
"""Time per solver iteration against the horizon N, with fitted log-log slopes.

Usage: scaling.py MICROBENCH_JSON --out OUT_STEM
MICROBENCH_JSON is Google Benchmark JSON from build/microbench (`make bench`).
Reads the `_median` aggregates of iteration/<solver>/N:<N> (the plain runs'
mean when the file has no aggregates). Left: time per iteration on log-log
axes, each solver's least-squares slope of log t against log N in the legend
(linear complexity in N: slope ~1). Right: the same time per node (t / N),
flat when the cost is linear. Prints the slopes, the ratio t(N=80)/t(N=5)
per solver (over the horizons it has when one is missing) and AGD/DDP per N.
A benchmark that reported an error (its solve diverged before the iteration
budget, so it has no time per iteration) is listed and left out of the fit.
"""
import argparse
import math

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from common import (PAPER_SOLVERS, fail, iteration_benchmarks, plt, read_json, real_time_us, save,
                    solver_colors, solver_order)



def iteration_times(doc, path):
    """({solver: {N: us per iteration}}, {(solver, N): error message})."""
    rows, errors = iteration_benchmarks(doc, path, lambda b: {"t": real_time_us(b, path)})
    if not rows:
        fail(f"{path}: no timed iteration/<solver>/N:<N> benchmark"
             + (f" ({len(errors)} reported errors)" if errors else ""))
    times = {}
    for (solver, n), row in rows.items():
        times.setdefault(solver, {})[n] = row["t"]
    return times, errors


def slope(ns, ts):
    """Least-squares slope of log t against log N (NaN with fewer than two horizons)."""
    if len(ns) < 2:
        return float("nan")
    return float(np.polyfit(np.log(ns), np.log(ts), 1)[0])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("microbench")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    doc = read_json(args.microbench)
    times, errors = iteration_times(doc, args.microbench)
    solvers = solver_order(times)
    colors = solver_colors(solvers)
    all_ns = sorted({n for s in solvers for n in times[s]} | {n for _, n in errors})

    load = doc.get("context", {}).get("load_avg")
    if load:
        print("load average while measuring (1/5/15 min): " + ", ".join(f"{x:.2f}" for x in load))
    print("time per iteration (us, median) by horizon N ('x': not timed, see below):")
    print(f"  {'solver':<9}" + "".join(f"{'N=' + str(n):>9}" for n in all_ns)
          + f"{'slope':>8}   ratio")
    fig, (ax, ax_node) = plt.subplots(1, 2, figsize=(11, 4.5))
    handles = []
    for s in solvers:
        ns = sorted(times[s])
        ts = [times[s][n] for n in ns]
        k = slope(ns, ts)
        cells = "".join(f"{times[s][n]:>9.1f}" if n in times[s] else
                        f"{'x' if (s, n) in errors else '-':>9}" for n in all_ns)
        ratio = f"{ts[-1] / ts[0]:.1f} (N={ns[-1]}/N={ns[0]})" if len(ns) > 1 else "-"
        print(f"  {s:<9}{cells}{k:>8.2f}   {ratio}")
        color = colors[s]
        ax.loglog(ns, ts, "o", color=color)
        if math.isnan(k):
            fitted = f"no slope: N={ns[0]} only"
        elif len(ns) < len(all_ns):
            fitted = f"slope {k:.2f}, N={ns[0]}-{ns[-1]} only"
        else:
            fitted = f"slope {k:.2f}"
        handles.append(Line2D([], [], color=color, marker="o", lw=1.2, label=f"{s}  ({fitted})"))
        if not math.isnan(k):
            intercept = np.mean(np.log(ts)) - k * np.mean(np.log(ns))
            fit_ns = np.array([ns[0], ns[-1]], dtype=float)
            ax.loglog(fit_ns, np.exp(intercept) * fit_ns ** k, "-", color=color, lw=1.2)
        ax_node.semilogx(ns, [t / n for n, t in zip(ns, ts)], "o-", color=color, label=s)
    if len(all_ns) > 1:
        print(f"  (t(N={all_ns[-1]})/t(N={all_ns[0]}) = {all_ns[-1] / all_ns[0]:.0f} when linear)")
    if errors:
        print("not timed (the benchmark reported an error):")
        for (s, n), message in sorted(errors.items()):
            print(f"  {s} N={n}: {message}")

    a, d = PAPER_SOLVERS
    if a in times and d in times:
        common_ns = sorted(set(times[a]) & set(times[d]))
        print(f"{a}/{d} time per iteration: "
              + ", ".join(f"N={n}: {times[a][n] / times[d][n]:.2f}" for n in common_ns))

    # A slope-1 guide through the geometric middle of all points, for the eye.
    timed_ns = sorted({n for s in solvers for n in times[s]})
    all_ts = [t for s in solvers for t in times[s].values()]
    if len(timed_ns) > 1:
        mid_n = math.exp(np.mean(np.log([n for s in solvers for n in times[s]])))
        mid_t = math.exp(np.mean(np.log(all_ts)))
        guide = np.array([timed_ns[0], timed_ns[-1]], dtype=float)
        ax.loglog(guide, mid_t * guide / mid_n, ":", color="gray", lw=1)
        handles.append(Line2D([], [], color="gray", ls=":", lw=1, label="slope 1 guide"))
    for a in (ax, ax_node):
        a.set_xlim(all_ns[0] / 1.25, all_ns[-1] * 1.25)
        a.set_xticks(all_ns)
        a.set_xticklabels([str(n) for n in all_ns])
        a.xaxis.set_minor_formatter(NullFormatter())
        a.set_xlabel("horizon N (nodes, dt = 0.2 s / N)")
        a.grid(True, which="both", alpha=0.3)
    ax.yaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.yaxis.set_minor_formatter(NullFormatter())
    ax.set_ylabel("time per iteration, median (µs)")
    ax.set_title("Time per iteration against horizon (log-log)")
    ax.legend(handles=handles, fontsize=8, loc="upper left",
              title="solver (least-squares slope of log t vs log N)", title_fontsize=8)
    ax_node.set_ylabel("time per iteration per node (µs / node)")
    ax_node.set_ylim(bottom=0, top=1.25 * ax_node.get_ylim()[1])
    ax_node.set_title("Per-node cost (flat = linear in N)")
    ax_node.legend(fontsize=8, loc="upper left", ncol=2)
    if errors:
        missing = {}
        for s, n in sorted(errors):
            missing.setdefault(s, []).append(str(n))
        note = "not timed (solve diverged before the iteration budget): " + "; ".join(
            f"{s} N={','.join(ns)}" for s, ns in missing.items())
        fig.supxlabel(note, fontsize=8, color="dimgray")
    save(fig, args.out)


if __name__ == "__main__":
    main()
