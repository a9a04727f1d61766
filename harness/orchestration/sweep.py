"""Sweeps: one base config run over axes of --set values, collected into one table.

Usage: python3 harness/orchestration sweep FILE --mpcbench PATH --out DIR [--jobs N]
                                           [--jobs-only | --collect-only]

FILE is a sweep (configs/README.md, "Sweeps"):
  {"base": "configs/circle.json", "set": ["solver.budget.iterations=8"],
   "axes": {"plant.payload_kg": [0, 1, 2], "solver.name": ["agd", "ddp"]},
   "mode": "grid", "seeds": [1, 2]}
(an axis of objects sets several keys together: "solver": [{"solver.name": "agd", ...}, ...];
the key "base" in an axis value names the run's config file instead of the sweep's base,
the key "name" the value's part of the run names; "name": "robots-{robot}-{solver}" at the top
names each run by its axes' parts, as configs/sweeps/robots.json does).
Each run is one job line in the format of configs/reproduce.jobs, written to
DIR/jobs.txt, run from the repository root through harness/orchestration/run_job.sh with
GNU parallel on the local cores (results in DIR/runs/, a job that is up to
date skipped), then collected into DIR/sweep.csv and DIR/sweep.json, one row
per run: its axis values, headline metrics and the file's extra "columns".
A "cut" ({"axis": A, "metric": M, "above": X, "per": P}) runs the values of
axis A in order and stops a line of runs (the runs that differ only in A)
after the first whose metric M (over metric P) is above X: its later runs
are rows with status "cut". Such a sweep runs its lines side by side, each
through run_job.sh, on a pool of --jobs workers.
--jobs-only writes DIR/jobs.txt (with a cut: every run's line) and stops (to
run the lines elsewhere, e.g. a Slurm array); --collect-only collects what
such a run left.
Exit codes: 0 done; 1 a job failed or a result is missing (named); 2 a bad
sweep file or argument: one line naming the file and the key, nothing written.
"""
import argparse
import concurrent.futures
import csv
import io
import itertools
import json
import os
import re
import shlex
import subprocess
import sys

from . import results

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SEED_KEY = "plant.seed"
BASE_KEY = "base"  # in an axis value: the run's config file
NAME_KEY = "name"  # in a bundle axis value: its part of the run names
NAME_PART = re.compile(r"^[A-Za-z0-9.+_-]+$")
PLACEHOLDER = re.compile(r"\{([^{}]*)\}")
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


def check_value(value, key, is_base):
    """An axis value of one key: a config file for the key "base", else a --set value."""
    if is_base:
        check_base(value, key)
    else:
        need(valid_value(value), key,
             f"must be a number, string, boolean or an array of them (got {json.dumps(value)})")


def check_seeds(seeds, key):
    need(isinstance(seeds, list) and seeds, key, "must be a non-empty array of integers")
    for i, s in enumerate(seeds):
        need(is_int(s) and 0 <= s <= 2**31 - 1, f"{key}[{i}]",
             f"must be an integer in [0, 2147483647] (got {json.dumps(s)})")
    need(len(set(seeds)) == len(seeds), key, "has a seed twice")


def check_base(base, key):
    need(isinstance(base, str) and base, key, "must be a config file's path")
    need(os.path.isfile(os.path.join(ROOT, base)), key,
         f"{base}: no such file (relative paths start at the repository root)")


def check_cut(cut, axes):
    need(isinstance(cut, dict), "cut", "must be an object {axis, metric, above[, per]}")
    for key in cut:
        need(key in ("axis", "metric", "above", "per"), f"cut.{key}", "unknown key")
    need(cut.get("axis") in axes, "cut.axis",
         f"must name an axis of the sweep (got {json.dumps(cut.get('axis'))})")
    for key in ["metric"] + (["per"] if "per" in cut else []):
        need(isinstance(cut.get(key), str) and KEY_PATH.match(cut[key]), f"cut.{key}",
             f"must be a metric's key path (got {json.dumps(cut.get(key))})")
    above = cut.get("above")
    need(isinstance(above, (int, float)) and not isinstance(above, bool), "cut.above",
         f"must be a number (got {json.dumps(above)})")


def check(doc):
    """The sweep, checked whole; raises SweepError naming the first bad key."""
    need(isinstance(doc, dict), "the document", "must be a JSON object")
    for key in doc:
        need(key in ("base", "set", "axes", "mode", "seeds", "cut", "columns", "name"), key,
             "unknown key")
    base = doc.get("base")
    check_base(base, "base")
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
                    if k == NAME_KEY:
                        need(isinstance(x, str) and NAME_PART.match(x), f"axes.{key}[{i}].{k}",
                             "must be a name part of letters, digits and . + _ -")
                        continue
                    check_value(x, f"axes.{key}[{i}].{k}", k == BASE_KEY)
                    need(k not in set_keys, f"axes.{key}[{i}].{k}",
                         f"is also given in set[{set_keys.get(k)}]")
            else:
                check_value(v, f"axes.{key}[{i}]", key == BASE_KEY)
        need(key not in set_keys, f"axes.{key}", f"is also given in set[{set_keys.get(key)}]")
    if mode == "zip" and axes:
        first = next(iter(axes))
        for key, values in axes.items():
            need(len(values) == len(axes[first]), f"axes.{key}",
                 f"has {len(values)} values; zip needs {len(axes[first])}, as axes.{first}")
    seeds = doc.get("seeds")
    if seeds is not None:
        check_seeds(seeds, "seeds")
        need(SEED_KEY not in axes and SEED_KEY not in set_keys, "seeds",
             f"{SEED_KEY} is also an axis or in set")
    cut = doc.get("cut")
    if cut is not None:
        check_cut(cut, axes)
    columns = doc.get("columns", [])
    need(isinstance(columns, list), "columns", "must be an array of metric key paths")
    taken = {"run", SEED_KEY, *axes, *(c for c, _ in METRICS)}
    for i, c in enumerate(columns):
        need(isinstance(c, str) and KEY_PATH.match(c), f"columns[{i}]",
             f"must be a metric's key path (got {json.dumps(c)})")
        need(c not in taken, f"columns[{i}]", f"{c} is already a column of the table")
        taken.add(c)
    name = doc.get("name")
    if name is not None:
        need(isinstance(name, str) and name, "name",
             "must be a run name template, e.g. \"robots-{robot}-{solver}\"")
        for placeholder in PLACEHOLDER.findall(name):
            need(placeholder in axes or (placeholder == "seed" and seeds is not None), "name",
                 "{seed}: the sweep has no seeds" if placeholder == "seed" else
                 f"{{{placeholder}}} names no axis of the sweep")
        need(NAME_PART.match(PLACEHOLDER.sub("x", name)), "name",
             "must be letters, digits, . + _ - and {axis} placeholders")
    return {"base": base, "set": sets, "axes": axes, "mode": mode, "seeds": seeds, "cut": cut,
            "columns": columns, "name": name}


def set_text(value):
    """A value as mpcbench --set reads it: JSON, or a string that is not JSON bare."""
    if isinstance(value, str):
        try:
            json.loads(value)
        except ValueError:
            return value
    return json.dumps(value, separators=(",", ":"))


def name_part(value, key=None):
    """A value in a run's name: a bundle by its "name", else its values joined with "-";
    a base by its stem."""
    if isinstance(value, dict):
        if NAME_KEY in value:
            return value[NAME_KEY]
        return "-".join(name_part(v, k) for k, v in value.items())
    if key == BASE_KEY:
        value = os.path.splitext(os.path.basename(value))[0]
    return re.sub(r"[^A-Za-z0-9.+-]", "_", set_text(value))


def assignments(key, value):
    """The (key, value) pairs of an axis value: one, or a bundle's each (its name aside)."""
    if isinstance(value, dict):
        return [(k, v) for k, v in value.items() if k != NAME_KEY]
    return [(key, value)]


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
        parts = [f"{label}-{name_part(v, k)}" for label, k, v in zip(labels, keys, combo)]
        if seed is not None:
            values[SEED_KEY] = seed
            parts.append(f"seed-{seed}")
        if sweep.get("name"):
            part = {k: name_part(v, k) for k, v in zip(keys, combo)}
            part["seed"] = str(seed)
            name = PLACEHOLDER.sub(lambda m: part[m.group(1)], sweep["name"])
        else:
            name = "_".join(parts) or stem
        need(name not in names, "axes",
             f"runs {names.get(name)} and {len(runs)} would both be named {name}")
        names[name] = len(runs)
        pairs = [p for k, v in values.items() for p in assignments(k, v)]
        base = next((v for k, v in reversed(pairs) if k == BASE_KEY), sweep["base"])
        sets = list(sweep["set"]) + [f"{k}={set_text(v)}" for k, v in pairs if k != BASE_KEY]
        line = " ".join(["{mpcbench}", "run", shlex.quote(base)] +
                        [f"--set {shlex.quote(s)}" for s in sets] + [f"--out {{out}}/{name}.json"])
        runs.append({"name": name, "values": values, "line": line})
    return runs


def read(path):
    """The sweep file's document (an input, not a result: no kind); raises SweepError."""
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        raise SweepError(f"cannot be read: {e.strerror}")
    except (ValueError, RecursionError) as e:  # RecursionError: nesting too deep
        raise SweepError(f"malformed JSON: {e}")


def load(path):
    """The sweep file's runs; raises SweepError (the message names the file)."""
    return expand(check(read(path)))


def lines_of(sweep, runs):
    """With a cut: the runs' indices by line (the runs differing only in the cut axis), each
    in the axis's order; without one, every run a line of its own."""
    if not sweep["cut"]:
        return [[i] for i in range(len(runs))]
    axis, lines = sweep["cut"]["axis"], {}
    for i, run in enumerate(runs):
        others = {k: v for k, v in run["values"].items() if k != axis}
        lines.setdefault(json.dumps(others, sort_keys=True), []).append(i)
    return list(lines.values())


def exceeds(metrics, cut):
    """Whether a run's result stops its line: its metric (over `per`) above the bound."""
    value = lookup(metrics, cut["metric"])
    if "per" in cut:
        per = lookup(metrics, cut["per"])
        value = value / per if isinstance(value, (int, float)) and per else None
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and value > cut["above"])


lookup = results.lookup


def result(run, runs_dir, mpcbench):
    """A run's metrics, or None when it has no up-to-date result.

    A result counts only beside its stamp (harness/orchestration/run_job.sh writes it, whole,
    after the job succeeded) for this very command: a job killed midway, or
    one of an earlier sweep under the same name, has none. An up-to-date file
    that is not a run's metrics raises results.ResultError.
    """
    out = os.path.join(runs_dir, run["name"] + ".json")
    stamp = os.path.join(runs_dir, run["name"] + ".stamp")
    command = run["line"].replace("{mpcbench}", mpcbench).replace("{out}", runs_dir)
    try:
        with open(stamp) as f:
            if f.readline().rstrip("\n") != command:
                return None
        if not os.path.isfile(out):
            return None
    except OSError:
        return None
    return results.read(out, "run")


def collect(sweep, runs, runs_dir, mpcbench, out_dir, source, load_average):
    """DIR/sweep.{csv,json} from the runs' results; exit 1 naming any run without one."""
    rows, missing = [None] * len(runs), []
    extra = [(c, c) for c in sweep["columns"]]
    for line in lines_of(sweep, runs):
        stopped = False
        for i in line:
            run = runs[i]
            row = {"run": run["name"], **run["values"]}
            metrics = None if stopped else result(run, runs_dir, mpcbench)
            if stopped:
                row.update({column: None for column, _ in METRICS + extra}, status="cut")
            elif metrics is None:
                missing.append(run["name"])
                continue
            else:
                row.update({column: lookup(metrics, path) for column, path in METRICS + extra})
                stopped = bool(sweep["cut"]) and exceeds(metrics, sweep["cut"])
            rows[i] = row
    missing.sort(key=[r["name"] for r in runs].index)
    if missing:
        print(f"sweep: {len(missing)} of {len(runs)} runs have no up-to-date result: "
              f"{', '.join(missing)}", file=sys.stderr)
        sys.exit(1)
    rows = [r for r in rows if r is not None]
    columns = list(rows[0]) if rows else ["run"]
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow(["" if row[c] is None else
                         json.dumps(row[c]) if isinstance(row[c], (list, dict, bool)) else row[c]
                         for c in columns])
    results.write_text(os.path.join(out_dir, "sweep.csv"), text.getvalue())
    results.write(os.path.join(out_dir, "sweep.json"),
                  {"sweep": source, "cut": sweep["cut"], "columns": columns,
                   "load_average": load_average, "rows": rows}, "sweep")
    print(f"sweep: {len(rows)} runs collected into {os.path.join(out_dir, 'sweep.csv')}")


def run_lines(sweep, runs, runs_dir, mpcbench, jobs):
    """Runs the sweep's jobs; False when one failed (run_job.sh names it).

    Without a cut, GNU parallel runs every line; with one, a pool of `jobs`
    workers runs each line's next run once its previous one finished below
    the cut (later lines wait in order). After a failure no new run starts.
    """
    script = os.path.join(ROOT, "harness", "orchestration", "run_job.sh")
    if not sweep["cut"]:
        return subprocess.run(
            ["parallel", "--will-cite", "--halt", "soon,fail=1", "-j", str(jobs), script,
             mpcbench, runs_dir, "{}"],
            input="".join(r["line"] + "\n" for r in runs), text=True, cwd=ROOT).returncode == 0

    def job(i):
        return subprocess.run([script, mpcbench, runs_dir, runs[i]["line"]], cwd=ROOT).returncode

    failed = False
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        pending = {pool.submit(job, line[0]): (line, 0) for line in lines_of(sweep, runs)}
        while pending:
            done, _ = concurrent.futures.wait(pending,
                                              return_when=concurrent.futures.FIRST_COMPLETED)
            for future in done:
                line, k = pending.pop(future)
                if future.cancelled():
                    continue
                if future.result():
                    failed = True
                    for other in pending:
                        other.cancel()
                elif not failed and k + 1 < len(line):
                    metrics = result(runs[line[k]], runs_dir, mpcbench)
                    if metrics is not None and not exceeds(metrics, sweep["cut"]):
                        pending[pool.submit(job, line[k + 1])] = (line, k + 1)
    return not failed


def run_sweep(sweep, runs, source, mpcbench, out, jobs, jobs_only=False, collect_only=False):
    """Runs and collects a checked sweep into OUT (exit 1 on a failed job or a missing
    result, naming it). tune builds its sweeps as documents and runs them here."""
    mpcbench, out_dir = os.path.realpath(mpcbench), os.path.realpath(out)
    runs_dir = os.path.join(out_dir, "runs")
    # The load around the runs: timing metrics depend on it (a rerun that skips
    # every run measures only the collection's).
    load_start = os.getloadavg()
    if not collect_only:
        os.makedirs(runs_dir, exist_ok=True)
        results.write_text(os.path.join(out_dir, "jobs.txt"),
                           "".join(r["line"] + "\n" for r in runs))
        print(f"sweep: {len(runs)} runs -> {os.path.join(out_dir, 'jobs.txt')}")
        if jobs_only:
            return
    try:
        if not collect_only and not run_lines(sweep, runs, runs_dir, mpcbench, jobs):
            print("sweep: a job failed (named above); no table written", file=sys.stderr)
            sys.exit(1)
        load_average = {"start": list(load_start), "end": list(os.getloadavg()),
                        "cores": os.cpu_count()}
        collect(sweep, runs, runs_dir, mpcbench, out_dir, source, load_average)
    except results.ResultError as e:
        print(f"sweep: {e}", file=sys.stderr)
        sys.exit(1)


def runner_parser(doc, what):
    """The command line of a script that runs sweeps: FILE --mpcbench PATH --out DIR --jobs N
    (args.file, the `what` file)."""
    parser = argparse.ArgumentParser(description=doc.split("\n")[0])
    parser.add_argument("file", help=f"the {what} file (JSON)")
    parser.add_argument("--mpcbench", required=True, help="the mpcbench binary")
    parser.add_argument("--out", required=True, help=f"the {what}'s directory")
    parser.add_argument("--jobs", type=int, default=os.cpu_count(), help="parallel jobs")
    return parser


def check_arguments(prog, args):
    """--mpcbench and --jobs of a script that runs sweeps: exit 2 naming the bad one."""
    if not (os.path.isfile(args.mpcbench) and os.access(args.mpcbench, os.X_OK)):
        print(f"{prog}: --mpcbench {args.mpcbench}: no such executable", file=sys.stderr)
        sys.exit(2)
    if args.jobs < 1:
        print(f"{prog}: --jobs {args.jobs}: must be >= 1", file=sys.stderr)
        sys.exit(2)


def main():
    parser = runner_parser(__doc__, "sweep")
    only = parser.add_mutually_exclusive_group()
    only.add_argument("--jobs-only", action="store_true", help="write DIR/jobs.txt only")
    only.add_argument("--collect-only", action="store_true", help="collect DIR/runs only")
    args = parser.parse_args()
    try:
        sweep = check(read(args.file))
        runs = expand(sweep)
    except SweepError as e:
        print(f"sweep: {args.file}: {e}", file=sys.stderr)
        sys.exit(2)
    check_arguments("sweep", args)
    run_sweep(sweep, runs, args.file, mpcbench=args.mpcbench, out=args.out, jobs=args.jobs,
            jobs_only=args.jobs_only, collect_only=args.collect_only)


if __name__ == "__main__":
    main()
