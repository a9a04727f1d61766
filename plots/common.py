"""What every figure script shares: reading result files with clear errors, and saving."""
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
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        fail(f"{path}: cannot be read ({e.strerror})")
    except json.JSONDecodeError as e:
        fail(f"{path}: not valid JSON ({e})")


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


def save(fig, out_stem):
    """Writes OUT_STEM.png and OUT_STEM.pdf."""
    os.makedirs(os.path.dirname(out_stem) or ".", exist_ok=True)
    fig.tight_layout()
    for ext in ("png", "pdf"):
        fig.savefig(f"{out_stem}.{ext}", dpi=150)
    plt.close(fig)
    print(f"wrote {out_stem}.png and .pdf")
