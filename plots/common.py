"""What every figure script shares: reading result files with clear errors, and saving."""
import argparse
import gzip
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SOLVER_COLORS = {"agd": "tab:orange", "gd": "tab:green", "nesterov": "tab:purple",
                 "ddp": "tab:blue", "ipopt": "black",
                 # the constrained solvers, apart from each other in one figure
                 "agd-al": "tab:red", "ddp-al": "tab:cyan", "ddp-box": "tab:brown"}
# The order of the paper's solvers in tables and legends; any other solver a
# result file holds follows them, by name.
SOLVER_ORDER = ["agd", "gd", "nesterov", "ddp", "ipopt"]
OTHER_COLORS = ["tab:red", "tab:brown", "tab:pink", "tab:olive", "tab:cyan", "tab:gray"]


def solver_order(names):
    """The names (from result files) in SOLVER_ORDER, then the rest sorted."""
    names = set(names)
    return [s for s in SOLVER_ORDER if s in names] + sorted(names - set(SOLVER_ORDER))


def solver_color(name):
    """A solver's colour: the paper's solvers fixed, others from a spare palette by name."""
    if name in SOLVER_COLORS:
        return SOLVER_COLORS[name]
    return OTHER_COLORS[sum(map(ord, name)) % len(OTHER_COLORS)]


def solver_params(m):
    """A run's solver.params as its config gave them ({} without)."""
    return m.get("config", {}).get("solver", {}).get("params", {})


def solver_label(m):
    """A run's solver with the options that make it another method (projection,
    multipliers reset every cycle)."""
    params = solver_params(m)
    name = m["solver"]
    if params.get("project_controls"):
        name += " (projection)"
    if params.get("reset_multipliers"):
        name += " (multipliers reset)"
    return name


def study_solvers(study):
    """The solvers of a `mpcbench solve` study, in solver_order."""
    return solver_order(k for k, v in study.items() if isinstance(v, dict) and "iterations" in v)


def fail(message):
    print(f"{os.path.basename(sys.argv[0])}: {message}", file=sys.stderr)
    sys.exit(2)


def read_json(path):
    """A JSON file, or a gzipped one (FILE.json.gz, as in results/reference/)."""
    try:
        with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
            return json.load(f)
    except OSError as e:
        fail(f"{path}: cannot be read ({e.strerror or e})")
    except json.JSONDecodeError as e:
        fail(f"{path}: not valid JSON ({e})")


def study_parser(doc):
    """The command line of the figures drawn from a study's tables: DIRECTORY --out DIR."""
    parser = argparse.ArgumentParser(description=doc.split("\n")[0])
    parser.add_argument("directory")
    parser.add_argument("--out", required=True)
    return parser


def runs_parser(doc):
    """The command line of the figures drawn from time series: LABEL=RUN.csv ... --out STEM."""
    parser = argparse.ArgumentParser(description=doc.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="LABEL=PATH.csv")
    parser.add_argument("--out", required=True)
    return parser


def labelled_csvs(specs, columns):
    """[(label, time series)] from LABEL=RUN.csv arguments, each with the named columns."""
    runs = []
    for spec in specs:
        label, sep, path = spec.partition("=")
        if not sep or not label or not path:
            fail(f"{spec}: expected LABEL=RUN.csv")
        ts = read_csv(path)
        missing = [c for c in ["t_s", *columns] if c not in ts]
        if missing:
            fail(f"{path}: no column {', '.join(missing)}")
        if not ts["t_s"]:
            fail(f"{path}: no rows")
        runs.append((label, ts))
    return runs


def read_csv(path):
    """The time series beside a metrics file, as {column: [floats]}."""
    try:
        with open(path) as f:
            header = f.readline().strip().split(",")
            columns = {name: [] for name in header}
            for line in f:
                for name, value in zip(header, line.strip().split(",")):
                    columns[name].append(float(value))
    except OSError as e:
        fail(f"{path}: cannot be read ({e.strerror})")
    except ValueError as e:
        fail(f"{path}: malformed ({e})")
    return columns


def save(fig, out_stem, rect=(0, 0, 1, 1)):
    """Writes OUT_STEM.png and OUT_STEM.pdf, the axes laid out inside rect (figure fractions)."""
    os.makedirs(os.path.dirname(out_stem) or ".", exist_ok=True)
    fig.tight_layout(rect=rect)
    for ext in ("png", "pdf"):
        fig.savefig(f"{out_stem}.{ext}", dpi=150)
    plt.close(fig)
    print(f"wrote {out_stem}.png and .pdf")


ITERATION = re.compile(r"^iteration/([^/]+)/N:(\d+)(/|$)")
TO_US = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}


def real_time_us(b, path):
    unit = b.get("time_unit", "ns")
    if unit not in TO_US or "real_time" not in b:
        fail(f"{path}: {b.get('name')}: no real_time or unknown time unit {unit!r}")
    return b["real_time"] * TO_US[unit]


def iteration_benchmarks(doc, path, values):
    """The iteration/<solver>/N:<N> benchmarks of a Google Benchmark file.

    values(b) turns one benchmark entry into a dict of floats. Returns
    ({(solver, N): values}, {(solver, N): error message}): the _median
    aggregates when the file has them, else the plain runs' means."""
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
        elif b.get("run_type") != "aggregate":
            plain.setdefault(key, []).append(values(b))
        elif b.get("aggregate_name") == "median":
            medians[key] = values(b)
    if not medians and plain:
        print("note: no _median aggregates in the file; using the plain runs' mean")
        medians = {k: {c: sum(r[c] for r in rows) / len(rows) for c in rows[0]}
                   for k, rows in plain.items()}
    return medians, {k: v for k, v in errors.items() if k not in medians}
