"""Compare two Google Benchmark JSON files (before and after a change).

Usage: python3 harness/orchestration bench_compare OLD.json NEW.json [--threshold 0.1]

For every benchmark present in both files prints the old and the new time,
the ratio new/old, and flags a ratio above 1 + threshold as SLOWER and one
below 1 - threshold as faster. The time of a benchmark is its `_median`
aggregate's real_time when the file has aggregates (--benchmark_repetitions),
else the mean real_time of its plain runs; units are normalised, and for
manual-time benchmarks real_time is the manual time. Benchmarks that
errored or are in only one file are listed, not compared; one timed in OLD
that reports an error in NEW (e.g. its solve now diverges) is LOST.

Exit status: 0 when nothing is slower beyond the threshold, 1 when something
is (or is LOST), so a script can gate on it; 2 on a missing or invalid file
or argument. (Google Benchmark's own format: no kind or schema field, checked
by its `benchmarks` list.)
"""
import argparse
import json
import math
import sys

TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def fail(message):
    print(f"bench_compare: {message}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        with open(path) as f:
            doc = json.load(f)
    except OSError as e:
        fail(f"{path}: cannot be read ({e.strerror})")
    except json.JSONDecodeError as e:
        fail(f"{path}: not valid JSON ({e})")
    if not isinstance(doc, dict) or not isinstance(doc.get("benchmarks"), list):
        fail(f"{path}: not Google Benchmark JSON (no 'benchmarks' list; "
             "write it with --benchmark_out=FILE --benchmark_out_format=json)")
    return doc


def run_name(b):
    """The benchmark's name without an aggregate suffix."""
    if "run_name" in b:
        return b["run_name"]
    name = b.get("name", "")
    aggregate = b.get("aggregate_name")
    if aggregate and name.endswith("_" + aggregate):
        return name[: -len(aggregate) - 1]
    return name


def times(doc, path):
    """({name: ns}, {name: cv}, {errored name: message}) in the file's order."""
    medians, cvs, plain, errors, order = {}, {}, {}, {}, []
    for i, b in enumerate(doc["benchmarks"]):
        if not isinstance(b, dict):
            fail(f"{path}: benchmarks[{i}] is not an object")
        name = run_name(b)
        if name not in order:
            order.append(name)
        if b.get("error_occurred"):
            errors[name] = b.get("error_message", "error")
            continue
        aggregate = b.get("aggregate_name")
        if b.get("run_type") == "aggregate" or (aggregate and "run_type" not in b):
            if aggregate == "cv":
                cvs[name] = b.get("real_time")  # a fraction (aggregate_unit "percentage")
            if aggregate != "median" or b.get("aggregate_unit", "time") != "time":
                continue
        unit = b.get("time_unit", "ns")
        value = b.get("real_time")
        if unit not in TO_NS:
            fail(f"{path}: {b.get('name')}: unknown time_unit {unit!r}")
        if not isinstance(value, (int, float)):
            fail(f"{path}: {b.get('name')}: no numeric real_time")
        ns = value * TO_NS[unit]
        if aggregate == "median":
            medians[name] = ns
        else:
            plain.setdefault(name, []).append(ns)
    result = {}
    for name in order:
        if name in medians:
            result[name] = medians[name]
        elif name in plain:
            result[name] = sum(plain[name]) / len(plain[name])
    return result, cvs, {n: m for n, m in errors.items() if n not in result}


def pretty(ns):
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("us", 1e3)):
        if abs(ns) >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def describe(label, path, doc):
    c = doc.get("context", {})
    load_avg = c.get("load_avg")
    extra = f", load avg {' '.join(f'{x:.2f}' for x in load_avg)}" if load_avg else ""
    print(f"{label}: {path} ({c.get('date', '?')}, {c.get('host_name', '?')}, "
          f"{c.get('num_cpus', '?')} cpus{extra})")


def main():
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n")[0],
        epilog="exit status: 0 ok, 1 something SLOWER or LOST, 2 bad input")
    parser.add_argument("old", help="Google Benchmark JSON before the change")
    parser.add_argument("new", help="Google Benchmark JSON after the change")
    parser.add_argument("--threshold", type=float, default=0.1,
                        help="flag ratios beyond 1 +- THRESHOLD (default 0.1, i.e. 10%%)")
    args = parser.parse_args()
    if not args.threshold >= 0:  # also rejects NaN
        fail(f"--threshold {args.threshold}: needs a threshold >= 0")

    old_doc, new_doc = load(args.old), load(args.new)
    old, old_cv, old_errors = times(old_doc, args.old)
    new, new_cv, new_errors = times(new_doc, args.new)
    describe("old", args.old, old_doc)
    describe("new", args.new, new_doc)
    both = [n for n in new if n in old]
    if not both and not any(n in old for n in new_errors):
        fail("no benchmark is in both files (are they from the same binary?)")

    show_cv = bool(old_cv or new_cv)
    width = max([len("benchmark")] + [len(n) for n in both] + [len(n) for n in new_errors])
    header = f"{'benchmark':<{width}}  {'old':>10}  {'new':>10}  {'new/old':>7}"
    if show_cv:
        header += f"  {'cv old/new':>11}"
    print(header)
    slower, faster = [], []
    for name in both:
        o, n = old[name], new[name]
        ratio = n / o if o > 0 else math.inf
        flag = ""
        if ratio > 1 + args.threshold:
            flag = "SLOWER"
            slower.append(name)
        elif ratio < 1 - args.threshold:
            flag = "faster"
            faster.append(name)
        line = f"{name:<{width}}  {pretty(o):>10}  {pretty(n):>10}  {ratio:>7.3f}"
        if show_cv:
            cv = "/".join(f"{100 * c:.0f}%" if isinstance(c, (int, float)) else "-"
                          for c in (old_cv.get(name), new_cv.get(name)))
            line += f"  {cv:>11}"
        print(line + (f"  {flag}" if flag else ""))

    # Timed before, an error now (e.g. a solve that now diverges): a regression.
    lost = [n for n in new_errors if n in old]
    for name in lost:
        print(f"{name:<{width}}  {pretty(old[name]):>10}  {'ERROR':>10}  {'':>7}  "
              f"LOST: {new_errors[name]}")
    only_old = [n for n in old if n not in new and n not in new_errors]
    only_new = [n for n in new if n not in old and n not in old_errors]
    for label, names in (("only in old (not compared)", only_old),
                         ("only in new (not compared)", only_new)):
        if names:
            print(f"{label}: {', '.join(names)}")
    for label, errors in (("errored in old", old_errors),
                          ("errored in new", {n: m for n, m in new_errors.items() if n not in lost})):
        if errors:
            print(f"{label}: " + "; ".join(f"{n} ({m})" for n, m in errors.items()))
    print(f"{len(both)} compared, threshold {100 * args.threshold:g}%: "
          f"{len(slower)} SLOWER, {len(faster)} faster"
          + (f", {len(lost)} LOST (timed in old, error in new)" if lost else ""))
    if show_cv:
        print("(cv: the repetitions' coefficient of variation; a ratio within a few cv is noise)")
    return 1 if slower or lost else 0


if __name__ == "__main__":
    sys.exit(main())
