#!/usr/bin/python3
"""Sweeps: one base config run over axes of --set values, collected into one table.

Usage: sweep.py FILE --mpcbench PATH --out DIR [--jobs N] [--jobs-only | --collect-only]

FILE is a sweep (configs/README.md, "Sweeps"):
  {"base": "configs/circle.json", "set": ["solver.budget.iterations=8"],
   "axes": {"plant.payload_kg": [0, 1, 2], "solver.name": ["agd", "ddp"]},
   "mode": "grid", "seeds": [1, 2]}
(an axis of objects sets several keys together: "solver": [{"solver.name": "agd", ...}, ...]).
Each run is one job line in the format of configs/reproduce.jobs, written to
DIR/jobs.txt, run from the repository root through harness/run_job.sh with
GNU parallel on the local cores (results in DIR/runs/, a job that is up to
date skipped), then collected into DIR/sweep.csv and DIR/sweep.json, one row
per run: its axis values and headline metrics.
--jobs-only writes DIR/jobs.txt and stops (to run the lines elsewhere, e.g. a
Slurm array); --collect-only collects what such a run left.
Exit codes: 0 done; 1 a job failed or a result is missing (named); 2 a bad
sweep file or argument: one line naming the file and the key, nothing written.
"""
import argparse
import csv
import io
import itertools
import json
import os
import re
import shlex
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SEED_KEY = "plant.seed"
KEY_PATH = re.compile(r"^[A-Za-z0-9_]+(\.[A-Za-z0-9_]+)*$")
# The headline metrics of a row: (column, path in the metrics file).
METRICS = [("status", "status"),
           ("tracking_error_mm.rms", "tracking_error_mm.rms"),
           ("running_cost.mean", "running_cost.mean"),
           ("solve_time_us.p50", "solve_time_us.p50"),
           ("solve_time_us.p99", "solve_time_us.p99"),
           ("deadline_misses", "deadline_misses")]


class SweepError(Exception):
    """A bad sweep file: the key path and what is wrong with it."""


def need(ok, key, what):
    if not ok:
        raise SweepError(f"{key}: {what}")


def is_int(value):
    return isinstance(value, int) and not isinstance(value, bool)


def valid_value(value):
    """A --set value: a JSON scalar or array of them; null is never a value."""
    if isinstance(value, list):
        return all(valid_value(v) and not isinstance(v, list) for v in value)
    return isinstance(value, (str, int, float, bool))


def check(doc):
    """The sweep, checked whole; raises SweepError naming the first bad key."""
    need(isinstance(doc, dict), "the document", "must be a JSON object")
    for key in doc:
        need(key in ("base", "set", "axes", "mode", "seeds"), key, "unknown key")
    base = doc.get("base")
    need(isinstance(base, str) and base, "base", "must be a config file's path")
    need(os.path.isfile(os.path.join(ROOT, base)), "base",
         f"{base}: no such file (relative paths start at the repository root)")
    sets = doc.get("set", [])
    need(isinstance(sets, list), "set", "must be an array of \"key.path=value\" strings")
    set_keys = {}
    for i, s in enumerate(sets):
        key = s.split("=", 1)[0] if isinstance(s, str) else ""
        need(isinstance(s, str) and "=" in s and KEY_PATH.match(key), f"set[{i}]",
             f"must be a \"key.path=value\" string (got {json.dumps(s)})")
        set_keys[key] = i
    axes = doc.get("axes", {})
    need(isinstance(axes, dict), "axes", "must be an object of key path to an array of values")
    mode = doc.get("mode", "grid")
    need(mode in ("grid", "zip"), "mode", f"must be \"grid\" or \"zip\" (got {json.dumps(mode)})")
    for key, values in axes.items():
        need(KEY_PATH.match(key), f"axes.{key}", "must be a key path (a.b.c)")
        need(isinstance(values, list) and values, f"axes.{key}", "must be a non-empty array")
        # A bundle axis (its values objects of key path to value) sets several
        # keys together, e.g. a solver with its budget.
        bundle = isinstance(values[0], dict)
        for i, v in enumerate(values):
            if bundle:
                need(isinstance(v, dict) and v, f"axes.{key}[{i}]",
                     f"must be a non-empty object of key path to value, as axes.{key}[0]")
                for k, x in v.items():
                    need(KEY_PATH.match(k), f"axes.{key}[{i}].{k}", "must be a key path (a.b.c)")
                    need(valid_value(x), f"axes.{key}[{i}].{k}",
                         f"must be a number, string, boolean or an array of them "
                         f"(got {json.dumps(x)})")
                    need(k not in set_keys, f"axes.{key}[{i}].{k}",
                         f"is also given in set[{set_keys.get(k)}]")
            else:
                need(valid_value(v), f"axes.{key}[{i}]",
                     f"must be a number, string, boolean or an array of them "
                     f"(got {json.dumps(v)})")
        need(key not in set_keys, f"axes.{key}", f"is also given in set[{set_keys.get(key)}]")
    if mode == "zip" and axes:
        first = next(iter(axes))
        for key, values in axes.items():
            need(len(values) == len(axes[first]), f"axes.{key}",
                 f"has {len(values)} values; zip needs {len(axes[first])}, as axes.{first}")
    seeds = doc.get("seeds")
    if seeds is not None:
        need(isinstance(seeds, list) and seeds, "seeds", "must be a non-empty array of integers")
        for i, s in enumerate(seeds):
            need(is_int(s) and 0 <= s <= 2**31 - 1, f"seeds[{i}]",
                 f"must be an integer in [0, 2147483647] (got {json.dumps(s)})")
        need(len(set(seeds)) == len(seeds), "seeds", "has a seed twice")
        need(SEED_KEY not in axes and SEED_KEY not in set_keys, "seeds",
             f"{SEED_KEY} is also an axis or in set")
    return {"base": base, "set": sets, "axes": axes, "mode": mode, "seeds": seeds}


def set_text(value):
    """A value as mpcbench --set reads it: JSON, or a string that is not JSON bare."""
    if isinstance(value, str):
        try:
            json.loads(value)
        except ValueError:
            return value
    return json.dumps(value, separators=(",", ":"))


def name_part(value):
    """A value in a run's name: a bundle by its values joined with "-"."""
    if isinstance(value, dict):
        return "-".join(name_part(v) for v in value.values())
    return re.sub(r"[^A-Za-z0-9.+-]", "_", set_text(value))


def assignments(key, value):
    """The --set strings of an axis value: one, or a bundle's each."""
    if isinstance(value, dict):
        return [f"{k}={set_text(v)}" for k, v in value.items()]
    return [f"{key}={set_text(value)}"]


def expand(sweep):
    """The runs, in order: [{"name", "values": {axis: value}, "line"}].

    grid: every combination, the first axis slowest; zip: the i-th value of
    every axis together. Seeds, when given, multiply either (slowest of all).
    """
    axes = sweep["axes"]
    keys = list(axes)
    if not keys:
        combos = [()]
    elif sweep["mode"] == "zip":
        combos = list(zip(*(axes[k] for k in keys)))
    else:
        combos = list(itertools.product(*(axes[k] for k in keys)))
    # A name part is the key's last component, unless two axes share it.
    last = [k.split(".")[-1] for k in keys]
    labels = [l if last.count(l) == 1 else k.replace(".", "_") for k, l in zip(keys, last)]
    seeds = sweep["seeds"] if sweep["seeds"] is not None else [None]
    stem = os.path.splitext(os.path.basename(sweep["base"]))[0]
    runs, names = [], {}
    for seed, combo in itertools.product(seeds, combos):
        values = dict(zip(keys, combo))
        parts = [f"{label}-{name_part(v)}" for label, v in zip(labels, combo)]
        if seed is not None:
            values[SEED_KEY] = seed
            parts.append(f"seed-{seed}")
        name = "_".join(parts) or stem
        need(name not in names, "axes",
             f"runs {names.get(name)} and {len(runs)} would both be named {name}")
        names[name] = len(runs)
        sets = list(sweep["set"]) + [a for k, v in values.items() for a in assignments(k, v)]
        line = " ".join(["{mpcbench}", "run", shlex.quote(sweep["base"])] +
                        [f"--set {shlex.quote(s)}" for s in sets] + [f"--out {{out}}/{name}.json"])
        runs.append({"name": name, "values": values, "line": line})
    return runs


def load(path):
    """The sweep file's runs; raises SweepError (the message names the file)."""
    try:
        with open(path) as f:
            doc = json.load(f)
    except OSError as e:
        raise SweepError(f"cannot be read: {e.strerror}")
    except (ValueError, RecursionError) as e:  # RecursionError: nesting too deep
        raise SweepError(f"malformed JSON: {e}")
    return expand(check(doc))


def lookup(metrics, path):
    value = metrics
    for part in path.split("."):
        if not isinstance(value, dict) or part not in value:
            return None
        value = value[part]
    return value


def write_atomically(path, text):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def collect(runs, runs_dir, mpcbench, out_dir, source):
    """DIR/sweep.{csv,json} from the runs' results; exit 1 naming any run without one.

    A result counts only beside its stamp (harness/run_job.sh writes it, whole,
    after the job succeeded) for this very command: a job killed midway, or
    one of an earlier sweep under the same name, has none.
    """
    rows, missing = [], []
    for run in runs:
        out = os.path.join(runs_dir, run["name"] + ".json")
        stamp = os.path.join(runs_dir, run["name"] + ".stamp")
        command = run["line"].replace("{mpcbench}", mpcbench).replace("{out}", runs_dir)
        try:
            with open(stamp) as f:
                current = f.readline().rstrip("\n") == command
            with open(out) as f:
                metrics = json.load(f)
        except (OSError, ValueError):
            current = False
        if not current:
            missing.append(run["name"])
            continue
        row = {"run": run["name"], **run["values"]}
        row.update({column: lookup(metrics, path) for column, path in METRICS})
        rows.append(row)
    if missing:
        print(f"sweep: {len(missing)} of {len(runs)} runs have no up-to-date result: "
              f"{', '.join(missing)}", file=sys.stderr)
        sys.exit(1)
    columns = list(rows[0]) if rows else ["run"]
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow(["" if row[c] is None else
                         json.dumps(row[c]) if isinstance(row[c], (list, dict, bool)) else row[c]
                         for c in columns])
    write_atomically(os.path.join(out_dir, "sweep.csv"), text.getvalue())
    write_atomically(os.path.join(out_dir, "sweep.json"),
                     json.dumps({"sweep": source, "columns": columns, "rows": rows}, indent=2)
                     + "\n")
    print(f"sweep: {len(rows)} runs collected into {os.path.join(out_dir, 'sweep.csv')}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("sweep", help="the sweep file (JSON)")
    parser.add_argument("--mpcbench", required=True, help="the mpcbench binary")
    parser.add_argument("--out", required=True, help="the sweep's directory")
    parser.add_argument("--jobs", type=int, default=os.cpu_count(), help="parallel jobs")
    only = parser.add_mutually_exclusive_group()
    only.add_argument("--jobs-only", action="store_true", help="write DIR/jobs.txt only")
    only.add_argument("--collect-only", action="store_true", help="collect DIR/runs only")
    args = parser.parse_args()
    try:
        runs = load(args.sweep)
    except SweepError as e:
        print(f"sweep: {args.sweep}: {e}", file=sys.stderr)
        sys.exit(2)
    if not (os.path.isfile(args.mpcbench) and os.access(args.mpcbench, os.X_OK)):
        print(f"sweep: --mpcbench {args.mpcbench}: no such executable", file=sys.stderr)
        sys.exit(2)
    if args.jobs < 1:
        print(f"sweep: --jobs {args.jobs}: must be >= 1", file=sys.stderr)
        sys.exit(2)
    mpcbench, out_dir = os.path.realpath(args.mpcbench), os.path.realpath(args.out)
    runs_dir = os.path.join(out_dir, "runs")
    if args.collect_only:
        collect(runs, runs_dir, mpcbench, out_dir, args.sweep)
        return
    os.makedirs(runs_dir, exist_ok=True)
    write_atomically(os.path.join(out_dir, "jobs.txt"), "".join(r["line"] + "\n" for r in runs))
    print(f"sweep: {len(runs)} runs -> {os.path.join(out_dir, 'jobs.txt')}")
    if args.jobs_only:
        return
    jobs = subprocess.run(
        ["parallel", "--will-cite", "--halt", "soon,fail=1", "-j", str(args.jobs),
         os.path.join(ROOT, "harness", "run_job.sh"), mpcbench, runs_dir, "{}"],
        input="".join(r["line"] + "\n" for r in runs), text=True, cwd=ROOT)
    if jobs.returncode:
        print("sweep: a job failed (named above); no table written", file=sys.stderr)
        sys.exit(1)
    collect(runs, runs_dir, mpcbench, out_dir, args.sweep)


if __name__ == "__main__":
    main()
