"""What every figure script shares: reading result files with clear errors, and saving."""
import gzip
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SOLVER_COLORS = {"agd": "tab:orange", "gd": "tab:green", "nesterov": "tab:purple",
                 "ddp": "tab:blue", "ipopt": "black"}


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
