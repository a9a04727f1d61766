"""What every figure script shares: reading result files with clear errors, and saving."""
import argparse
import gzip
import hashlib
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The result files' reader (kind, schema) is the orchestration package's.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from harness.orchestration import results  # noqa: E402

# Solver names come from the result files, so their colours come from the
# names: each name's place in the palette is a hash of it (the same in every
# figure), moved on to the next free colour when another solver of the same
# figure has it; the reference (its role) is drawn black.
PALETTE = ["tab:orange", "tab:blue", "tab:green", "tab:purple", "tab:red", "tab:cyan",
           "tab:brown", "tab:pink", "tab:olive", "tab:gray"]
# The two solvers the paper compares: REPORT.md's claims and fidelity tables are
# about them (the paper's subject, not a list of the registry's solvers; every
# other solver, and the reference by its roles, comes from the result files).
PAPER_SOLVERS = ("agd", "ddp")


def solver_order(names):
    """The solver names (from result files) sorted, each once."""
    return sorted(set(names))


def _hashed(name):
    return int(hashlib.sha1(name.encode()).hexdigest(), 16) % len(PALETTE)


def solver_colors(names):
    """{name: colour} for the solvers of one figure: by hash, no two alike (up to ten)."""
    colors, taken = {}, set()
    for name in solver_order(names):
        i = _hashed(name)
        for step in range(len(PALETTE)):
            if (i + step) % len(PALETTE) not in taken:
                i = (i + step) % len(PALETTE)
                break
        taken.add(i)
        colors[name] = PALETTE[i]
    return colors


def solver_color(name):
    """A solver's colour on its own: its hashed palette entry."""
    return PALETTE[_hashed(name)]


def is_reference(m):
    """Whether a run's (or a solve study entry's) solver is the reference, by its roles."""
    return "reference" in m.get("solver_roles", m.get("roles", []))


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
    return solver_order(study["solvers"])


def study_reference(study):
    """The name of a solve study's reference solver (its roles), or None."""
    return next((n for n, s in study["solvers"].items() if "reference" in s["roles"]), None)


def fail(message):
    print(f"{os.path.basename(sys.argv[0])}: {message}", file=sys.stderr)
    sys.exit(2)


def read_json(path):
    """A JSON file that is not one of mpcbench's results (a Google Benchmark file)."""
    try:
        with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
            return json.load(f)
    except OSError as e:
        fail(f"{path}: cannot be read ({e.strerror or e})")
    except json.JSONDecodeError as e:
        fail(f"{path}: not valid JSON ({e})")


def read_result(path, kind):
    """A result file of kind (run, solve, soak, sweep, tuning; FILE.json.gz too), or exit 2
    with one line naming the file and the key."""
    try:
        return results.read(path, kind)
    except results.ResultError as e:
        fail(str(e))


def roles_beside(csv_path):
    """The solver roles of the run whose time series is csv_path (its metrics file beside
    it, RUN.json), [] when there is none."""
    metrics = os.path.splitext(csv_path)[0] + ".json"
    return read_result(metrics, "run")["solver_roles"] if os.path.isfile(metrics) else []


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
