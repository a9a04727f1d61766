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
import re

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from common import SOLVER_COLORS, fail, plt, read_json, save

SOLVERS = ["agd", "gd", "nesterov", "ddp"]
ITERATION = re.compile(r"^iteration/([^/]+)/N:(\d+)(/|$)")
TO_US = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}


def iteration_times(doc, path):
    """({solver: {N: us per iteration}}, {(solver, N): error message}).

    Medians when the file has aggregates, else the plain runs' means."""
    if not isinstance(doc, dict) or not isinstance(doc.get("benchmarks"), list):
        fail(f"{path}: not Google Benchmark JSON (no 'benchmarks' list)")
    medians, plain, errors = {}, {}, {}
    for b in doc["benchmarks"]:
        m = ITERATION.match(b.get("run_name", b.get("name", "")))
        if not m:
            continue
        key = (m.group(1), int(m.group(2)))
        if b.get("error_occurred"):
            errors[key] = b.get("error_message", "error")
            continue
        unit = b.get("time_unit", "ns")
        if unit not in TO_US or "real_time" not in b:
            fail(f"{path}: {b.get('name')}: no real_time or unknown time unit {unit!r}")
        t = b["real_time"] * TO_US[unit]
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[key] = t
        else:
            plain.setdefault(key, []).append(t)
    source = medians or {k: sum(v) / len(v) for k, v in plain.items()}
    if not source:
        fail(f"{path}: no timed iteration/<solver>/N:<N> benchmark"
             + (f" ({len(errors)} reported errors)" if errors else ""))
    if not medians:
        print("note: no _median aggregates in the file; using the plain runs' mean")
    times = {}
    for (solver, n), t in source.items():
        times.setdefault(solver, {})[n] = t
    return times, {k: v for k, v in errors.items() if k not in source}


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
    solvers = [s for s in SOLVERS if s in times] + sorted(s for s in times if s not in SOLVERS)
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
        color = SOLVER_COLORS.get(s)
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

    if "agd" in times and "ddp" in times:
        common_ns = sorted(set(times["agd"]) & set(times["ddp"]))
        print("AGD/DDP time per iteration: "
              + ", ".join(f"N={n}: {times['agd'][n] / times['ddp'][n]:.2f}" for n in common_ns))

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
        a.set_xlabel("horizon N (nodes, dt = 0.04 s)")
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
