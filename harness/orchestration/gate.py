"""Regression gate: short deterministic runs against committed thresholds.

Usage: python3 harness/orchestration gate [--gate configs/gate.json]
           [--mpcbench build/mpcbench] [--override SOLVER:key.path=value ...]
           [--update] [--margin M]

Runs every entry of the gate file (a config plus --set overrides, under an
iteration budget so the metrics are deterministic), compares each listed
metric with its threshold (a metric must be <= its threshold; "status" must
be "ok"), times the speed check's two solvers (speed.solvers, e.g. AGD
against DDP) per iteration in one `mpcbench solve` process (a ratio, never
an absolute time), prints one table row per check
and exits 1 naming every failure (2 on a bad gate file or argument).
--override applies a --set to the runs of one solver (how the tests degrade
it on purpose; not to the speed check). --update re-measures and rewrites
the thresholds as measured x (1 + margin), rounded up (the speed ratio: x (1
+ 5 margin), at most 1), printing the diff; it refuses when a run did not
end ok or a metric is missing.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

from . import results

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def fail(message, code=2):
    """Exit 2 on bad input; code 1 when a check or a run fails."""
    print(f"gate: {message}", file=sys.stderr)
    sys.exit(code)


def is_number(value):
    """A finite number that a double holds (JSON's integers have no limit)."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        return False
    try:
        return math.isfinite(value)
    except OverflowError:  # an integer past a double's range
        return False


def lookup(metrics, path):
    """The number at a dotted path (list items by index), None if there is none."""
    value = results.lookup(metrics, path)
    return value if is_number(value) else None


def round_up(x):
    """To 3 decimals, never below x: a threshold must pass the run it came from."""
    return math.ceil(x * 1000) / 1000


def load_gate(path):
    """The gate file, checked whole before anything runs."""
    try:
        with open(path) as f:
            gate = json.load(f)
    except (OSError, ValueError, RecursionError) as e:  # RecursionError: nesting too deep
        fail(f"{path}: {e}")

    def need(ok, key, what):
        if not ok:
            fail(f"{path}: {key}: {what}")

    need(isinstance(gate, dict), "the document", "must be an object")
    need("margin" not in gate or (is_number(gate["margin"]) and gate["margin"] >= 0),
         "margin", "must be a number >= 0")
    runs = gate.get("runs")
    need(isinstance(runs, list) and runs, "runs", "must be a non-empty array")
    for i, entry in enumerate(runs):
        key = f"runs[{i}]"
        need(isinstance(entry, dict), key, "must be an object")
        for field in ("name", "config", "solver"):
            need(isinstance(entry.get(field), str) and entry[field], f"{key}.{field}",
                 "must be a non-empty string")
        need(os.path.isfile(os.path.join(ROOT, "configs", entry["config"])), f"{key}.config",
             f"no such file configs/{entry['config']}")
        sets = entry.get("set", {})
        need(isinstance(sets, dict), f"{key}.set", "must be an object")
        for k, v in sets.items():
            need(v is not None, f"{key}.set.{k}", "must not be null")
        thresholds = entry.get("thresholds")
        need(isinstance(thresholds, dict), f"{key}.thresholds", "must be an object")
        for metric, threshold in thresholds.items():
            need(is_number(threshold), f"{key}.thresholds.{metric}", "must be a number")
    speed = gate.get("speed")
    need(isinstance(speed, dict), "speed", "must be an object")
    need(is_number(speed.get("iterations")) and isinstance(speed["iterations"], int)
         and speed["iterations"] > 0,
         "speed.iterations", "must be a positive integer")
    pair = speed.get("solvers")
    need(isinstance(pair, list) and len(pair) == 2 and all(isinstance(n, str) and n for n in pair)
         and pair[0] != pair[1], "speed.solvers",
         "must be two solver names [timed, against], e.g. [\"agd\", \"ddp\"]")
    need(is_number(speed.get("max_iteration_time_ratio")),
         "speed.max_iteration_time_ratio", "must be a number")
    return gate


def mpcbench(args, exe):
    try:
        result = subprocess.run([exe] + args, capture_output=True, text=True)
    except OSError as e:
        fail(f"--mpcbench {exe}: {e.strerror}")
    if result.returncode != 0:
        # mpcbench's error is its last line (progress lines come before it).
        lines = result.stderr.strip().splitlines() or ["(no message)"]
        fail(f"mpcbench {' '.join(args)}: exit {result.returncode}: {lines[-1]}", code=1)
    return result


def run_entry(entry, exe, overrides, workdir):
    config = os.path.join(ROOT, "configs", entry["config"])
    out = os.path.join(workdir, entry["name"] + ".json")
    args = ["run", config, "--out", out]
    for key, value in entry.get("set", {}).items():
        args += ["--set", f"{key}={json.dumps(value)}"]
    for solver, assignment in overrides:
        if solver == entry["solver"]:
            args += ["--set", assignment]
    args += ["--set", f"solver.name={json.dumps(entry['solver'])}"]
    mpcbench(args, exe)
    return read_result(out, "run")


def read_result(path, kind):
    try:
        return results.read(path, kind)
    except results.ResultError as e:
        fail(str(e), code=1)


def speed_ratio(speed, exe, overrides, workdir):
    """The first solver's time per iteration over the second's, both timed in one process."""
    out = os.path.join(workdir, "speed.json")
    args = ["solve", os.path.join(ROOT, "configs", "circle.json"),
            "--solvers", ",".join(speed["solvers"]),
            "--set", f"solver.budget.iterations={speed['iterations']}",
            "--set", "solver.budget.mode=\"iterations\"", "--out", out]
    for solver, assignment in overrides:
        print(f"gate: note: {solver}:{assignment} is not applied to the speed check")
    mpcbench(args, exe)
    study = read_result(out, "solve")["solvers"]
    per = []
    for name in speed["solvers"]:
        its = study[name]["iterations"]
        if not its:
            fail(f"{out}: solvers.{name}.iterations: empty (the solve {study[name]['status']})",
                 code=1)
        per.append(its[-1]["elapsed_us"] / len(its))
    return per[0] / per[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--gate", default=os.path.join(ROOT, "configs", "gate.json"))
    parser.add_argument("--mpcbench", default=os.path.join(ROOT, "build", "mpcbench"))
    parser.add_argument("--override", action="append", default=[],
                        help="SOLVER:key.path=value, a --set for that solver's runs")
    parser.add_argument("--update", action="store_true")
    parser.add_argument("--margin", type=float, default=None)
    args = parser.parse_args()

    gate = load_gate(args.gate)
    if args.margin is not None and not (math.isfinite(args.margin) and args.margin >= 0):
        fail(f"--margin {args.margin}: must be a number >= 0")
    solvers = {entry["solver"] for entry in gate["runs"]}
    overrides = []
    for o in args.override:
        if ":" not in o or "=" not in o:
            fail(f"--override {o}: expected SOLVER:key.path=value")
        solver, assignment = o.split(":", 1)
        if solver not in solvers:
            fail(f"--override {o}: no gate run uses solver '{solver}' "
                 f"(runs use: {', '.join(sorted(solvers))})")
        overrides.append((solver, assignment))
    margin = args.margin if args.margin is not None else gate.get("margin", 0.2)

    rows, failures = [], []
    with tempfile.TemporaryDirectory() as workdir:
        for entry in gate["runs"]:
            metrics = run_entry(entry, args.mpcbench, overrides, workdir)
            status = metrics.get("status")
            rows.append((entry["name"], "status", "ok", status, status == "ok"))
            for path, threshold in entry["thresholds"].items():
                value = lookup(metrics, path)
                if args.update and value is not None:
                    entry["thresholds"][path] = threshold = round_up(value * (1 + margin))
                ok = value is not None and value <= threshold
                rows.append((entry["name"], path, threshold, value, ok))
        speed = gate["speed"]
        ratio = speed_ratio(speed, args.mpcbench, overrides, workdir)
        if args.update:
            # Timing ratios wander more than deterministic metrics on a shared
            # machine: five margins, capped where the first would lose its advantage.
            speed["max_iteration_time_ratio"] = min(1.0, round_up(ratio * (1 + 5 * margin)))
        limit = speed["max_iteration_time_ratio"]
        rows.append(("speed", "/".join(speed["solvers"]) + " time per iteration", limit,
                     round(ratio, 3), ratio <= limit))

    print(f"{'run':<18} {'metric':<34} {'threshold':>10} {'measured':>10}  verdict")
    for name, metric, threshold, value, ok in rows:
        if value is None:
            shown = "missing"
        else:
            shown = f"{value:.3f}" if isinstance(value, float) else str(value)
        print(f"{name:<18} {metric:<34} {str(threshold):>10} {shown:>10}  {'pass' if ok else 'FAIL'}")
        if not ok:
            failures.append(f"{name} {metric} = {shown} (threshold {threshold})")

    if args.update:
        # Thresholds learnt from a failed run, or kept for a missing metric,
        # would fail the next gate.
        broken = [f for f in failures if " status = " in f or " = missing " in f]
        if broken:
            fail("not updating, these would fail the next gate: " + "; ".join(broken), code=1)
        before = open(args.gate).read()
        after = json.dumps(gate, indent=2) + "\n"
        with open(args.gate, "w") as f:
            f.write(after)
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as old:
            old.write(before)
        subprocess.run(["diff", "-u", old.name, args.gate])
        os.unlink(old.name)
        print(f"gate: thresholds rewritten in {args.gate} (margin {margin})")
        return
    if failures:
        for f in failures:
            print(f"gate: FAIL {f}", file=sys.stderr)
        sys.exit(1)
    print(f"gate: all {len(rows)} checks pass")


if __name__ == "__main__":
    main()
