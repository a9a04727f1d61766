#!/usr/bin/python3
"""Regression gate: short deterministic runs against committed thresholds.

Usage: gate.py [--gate configs/gate.json] [--mpcbench build/mpcbench]
               [--override SOLVER:key.path=value ...] [--update] [--margin M]

Runs every entry of the gate file (a config plus --set overrides, under an
iteration budget so the metrics are deterministic), compares each listed
metric with its threshold (a metric must be <= its threshold; "status" must
be "ok"), times AGD against DDP per iteration in one `mpcbench solve`
process (a ratio, never an absolute time), prints one table row per check
and exits 1 naming every failure. --override applies a --set to the runs of
one solver (how the tests degrade it on purpose). --update re-measures and
rewrites the thresholds as measured x (1 + margin) (the speed ratio: x (1 + 5
margin), at most 1), printing the diff.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fail(message):
    print(f"gate: {message}", file=sys.stderr)
    sys.exit(2)


def lookup(metrics, path):
    value = metrics
    for part in path.split("."):
        if isinstance(value, list):
            value = value[int(part)]
        elif isinstance(value, dict) and part in value:
            value = value[part]
        else:
            return None
    return value


def mpcbench(args, exe):
    result = subprocess.run([exe] + args, capture_output=True, text=True)
    if result.returncode != 0:
        fail(f"mpcbench {' '.join(args)}: exit {result.returncode}: {result.stderr.strip()}")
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
    with open(out) as f:
        return json.load(f)


def speed_ratio(speed, exe, overrides, workdir):
    """AGD's time per iteration over DDP's, both timed in one process."""
    out = os.path.join(workdir, "speed.json")
    args = ["solve", os.path.join(ROOT, "configs", "circle.json"), "--solvers", "agd,ddp",
            "--set", f"solver.budget.iterations={speed['iterations']}",
            "--set", "solver.budget.mode=\"iterations\"", "--out", out]
    for solver, assignment in overrides:
        if solver in ("agd", "ddp") and assignment.startswith("solver.params"):
            print(f"gate: note: {solver}:{assignment} is not applied to the speed check")
    mpcbench(args, exe)
    with open(out) as f:
        study = json.load(f)
    per = {}
    for name in ("agd", "ddp"):
        its = study[name]["iterations"]
        per[name] = its[-1]["elapsed_us"] / len(its)
    return per["agd"] / per["ddp"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--gate", default=os.path.join(ROOT, "configs", "gate.json"))
    parser.add_argument("--mpcbench", default=os.path.join(ROOT, "build", "mpcbench"))
    parser.add_argument("--override", action="append", default=[],
                        help="SOLVER:key.path=value, a --set for that solver's runs")
    parser.add_argument("--update", action="store_true")
    parser.add_argument("--margin", type=float, default=None)
    args = parser.parse_args()

    try:
        with open(args.gate) as f:
            gate = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"{args.gate}: {e}")
    overrides = []
    for o in args.override:
        if ":" not in o or "=" not in o:
            fail(f"--override {o}: expected SOLVER:key.path=value")
        overrides.append(tuple(o.split(":", 1)))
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
                    entry["thresholds"][path] = threshold = round(value * (1 + margin), 3)
                ok = value is not None and value <= threshold
                rows.append((entry["name"], path, threshold, value, ok))
        speed = gate["speed"]
        ratio = speed_ratio(speed, args.mpcbench, overrides, workdir)
        if args.update:
            # Timing ratios wander more than deterministic metrics on a shared
            # machine: five margins, capped where AGD would lose its advantage.
            speed["max_agd_over_ddp_iteration_time"] = round(min(1.0, ratio * (1 + 5 * margin)), 3)
        limit = speed["max_agd_over_ddp_iteration_time"]
        rows.append(("speed", "agd/ddp time per iteration", limit, round(ratio, 3), ratio <= limit))

    print(f"{'run':<18} {'metric':<34} {'threshold':>10} {'measured':>10}  verdict")
    for name, metric, threshold, value, ok in rows:
        shown = f"{value:.3f}" if isinstance(value, float) else str(value)
        print(f"{name:<18} {metric:<34} {str(threshold):>10} {shown:>10}  {'pass' if ok else 'FAIL'}")
        if not ok:
            failures.append(f"{name} {metric} = {shown} (threshold {threshold})")

    if args.update:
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
