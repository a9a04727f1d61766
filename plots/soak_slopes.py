#!/usr/bin/python3
"""Prints the slopes of soak runs (mpcbench soak): resident memory and solve-time p99.

Usage: soak_slopes.py SOAK.json [...]

Per file: the least-squares slope over its samples, per minute of simulated
time, of resident memory (kB/min) and of the windows' solve-time p99 and p50
(us/min), beside the first and last values, the run's status and its largest
tracking error. Exits 2 naming a file that is not a soak result.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from harness.orchestration import results  # noqa: E402


def slope(xs, ys):
    """Least-squares slope of ys over xs; None for fewer than two points."""
    n = len(xs)
    if n < 2:
        return None
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else None


def fmt(value, spec):
    return "n/a" if value is None else format(value, spec)


def summary(path):
    soak = results.read(path, "soak")
    samples = soak["samples"]
    minutes = [s["t_s"] / 60 for s in samples]
    rss = [s["rss_kb"] for s in samples]
    p99 = [s["solve_time_us"]["p99"] for s in samples]
    p50 = [s["solve_time_us"]["p50"] for s in samples]
    tracking_max = max((s["tracking_error_max_mm"] for s in samples), default=None)
    line = (f"{soak['solver']}: {soak['status']}, {soak['cycles']} cycles, {soak['pushes']} pushes,"
            f" {len(samples)} samples every {soak['sample_s']:g} s of {soak['sampled_in']}")
    if samples:
        line += (f"\n  resident memory {rss[0]:.0f} -> {rss[-1]:.0f} kB,"
                 f" slope {fmt(slope(minutes, rss), '.3g')} kB/min"
                 f"\n  solve time p99 {p99[0]:.1f} -> {p99[-1]:.1f} us,"
                 f" slope {fmt(slope(minutes, p99), '.3g')} us/min"
                 f" (min {min(p99):.1f}, max {max(p99):.1f});"
                 f" p50 slope {fmt(slope(minutes, p50), '.3g')} us/min"
                 f"\n  tracking error max {tracking_max:.2f} mm,"
                 f" deadline misses {sum(s['deadline_misses'] for s in samples)},"
                 f" wall {soak['wall_time_s']:.0f} s")
    if "divergence" in soak:
        line += f"\n  diverged at cycle {soak['diverged_at_cycle']}: {soak['divergence']}"
    return line


def main():
    if len(sys.argv) < 2:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        sys.exit(2)
    for path in sys.argv[1:]:
        try:
            print(f"{path}: {summary(path)}")
        except results.ResultError as e:
            print(f"soak_slopes: {e}", file=sys.stderr)
            sys.exit(2)
        except (KeyError, TypeError) as e:
            print(f"soak_slopes: {path}: not a soak result ({type(e).__name__}: {e})",
                  file=sys.stderr)
            sys.exit(2)


if __name__ == "__main__":
    main()
