#!/usr/bin/python3
"""Where one solver iteration's time goes: derivatives, algebra, rollout.

Usage: time_split.py MICROBENCH_JSON --out OUT_STEM
MICROBENCH_JSON is Google Benchmark JSON from build/microbench (`make bench`).
One stacked bar per solver from the counters derivatives_us, algebra_us and
rollout_us (as each solver books its time) of the `_median` aggregate of
iteration/<solver>/N:<N> (the plain runs' mean when the file has no
aggregates), at N = 5 and, when measured, in a second panel at N = 80. A
black tick marks the measured median time per iteration (the counters are
medians of their own, so they need not add up to it exactly). A benchmark
that reported an error (its solve diverged) is marked "not timed".
"""
import argparse
import re

from matplotlib.lines import Line2D

from common import fail, iteration_benchmarks, plt, read_json, real_time_us, save, solver_order

HORIZONS = [5, 80]
PARTS = [("derivatives_us", "derivatives (calcDiff / gradient)", "tab:red"),
         ("algebra_us", "algebra (backward pass, update)", "tab:gray"),
         ("rollout_us", "rollout (incl. line search)", "tab:cyan")]


def splits(doc, path):
    """({(solver, N): {counter: us, "total": us}}, {(solver, N): error message})."""
    def values(b):
        missing = [c for c, _, _ in PARTS if c not in b]
        if missing:
            fail(f"{path}: {b['name']}: no counter {', '.join(missing)}")
        row = {c: float(b[c]) for c, _, _ in PARTS}
        row["total"] = real_time_us(b, path)
        return row
    return iteration_benchmarks(doc, path, values)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("microbench")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    data, errors = splits(read_json(args.microbench), args.microbench)
    horizons = [n for n in HORIZONS if any(k[1] == n for k in list(data) + list(errors))]
    if not any(k[1] == HORIZONS[0] for k in data):
        fail(f"{args.microbench}: no timed iteration benchmark at N = {HORIZONS[0]}")

    fig, axes = plt.subplots(1, len(horizons), figsize=(5.5 * len(horizons), 4.3), squeeze=False)
    print(f"{'solver':<9}{'N':>4}{'deriv us':>10}{'algebra us':>12}{'rollout us':>12}"
          f"{'sum us':>9}{'median us':>11}   shares (d/a/r)")
    for ax, n in zip(axes[0], horizons):
        present = solver_order(s for s, m in list(data) + list(errors) if m == n)
        zero = dict.fromkeys([c for c, _, _ in PARTS] + ["total"], 0.0)
        row = {s: data.get((s, n), zero) for s in present}
        bottoms = [0.0] * len(present)
        for counter, label, color in PARTS:
            values = [row[s][counter] for s in present]
            ax.bar(range(len(present)), values, 0.6, bottom=bottoms, color=color, label=label)
            for i, (v, b) in enumerate(zip(values, bottoms)):
                total = sum(row[present[i]][c] for c, _, _ in PARTS)
                if total > 0 and v / total >= 0.08:
                    ax.text(i, b + v / 2, f"{100 * v / total:.0f}%", ha="center", va="center",
                            fontsize=8, color="white" if color != "tab:cyan" else "black")
            bottoms = [b + v for b, v in zip(bottoms, values)]
        timed = [i for i, s in enumerate(present) if (s, n) in data]
        totals = [row[s]["total"] for s in present]
        ax.scatter(timed, [totals[i] for i in timed], marker="_", s=900, color="black", zorder=3)
        for i, (s, t) in enumerate(zip(present, totals)):
            if (s, n) not in data:
                m = re.match(r"(\w+) after (\d+) of (\d+) iterations", errors[(s, n)])
                reason = (f"{m.group(1)}\nafter {m.group(2)}/{m.group(3)}\niterations" if m
                          else errors[(s, n)][:20])
                ax.text(i, 0.03, "not timed:\n" + reason, transform=ax.get_xaxis_transform(),
                        ha="center", va="bottom", fontsize=7, color="dimgray")
                print(f"{s:<9}{n:>4}   not timed: {errors[(s, n)]}")
                continue
            ax.annotate(f"{t:.0f} µs", (i, max(t, bottoms[i])), xytext=(0, 4),
                        textcoords="offset points", ha="center", va="bottom", fontsize=8)
            d = data[(s, n)]
            parts = [d[c] for c, _, _ in PARTS]
            shares = "/".join(f"{100 * p / sum(parts):.0f}" for p in parts) if sum(parts) else "-"
            print(f"{s:<9}{n:>4}" + "".join(f"{p:>{w}.1f}" for p, w in zip(parts, (10, 12, 12)))
                  + f"{sum(parts):>9.1f}{t:>11.1f}   {shares} %")
        ax.set_xticks(range(len(present)))
        ax.set_xticklabels(present)
        ax.set_xlabel("solver")
        ax.set_ylabel("time per iteration (µs)")
        ax.set_ylim(top=1.55 * max(max(totals), max(bottoms)))  # room for the legend
        ax.set_xlim(-0.6, len(present) - 0.4)
        ax.set_title(f"One iteration's time split, N = {n}")
        ax.grid(True, axis="y", alpha=0.3)
    handles, _ = axes[0][0].get_legend_handles_labels()
    handles.append(Line2D([], [], color="black", marker="_", ls="none", markersize=14,
                          label="measured median time per iteration"))
    axes[0][0].legend(handles=handles, fontsize=8, loc="upper left")
    save(fig, args.out)


if __name__ == "__main__":
    main()
