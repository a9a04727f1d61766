"""The reproduce job list: configs/reproduce.jobs with its sweep lines expanded.

Usage: python3 harness/orchestration jobs [FILE]   (default configs/reproduce.jobs)

Prints one job line a line (the format harness/orchestration/run_job.sh runs: {mpcbench}
and {out} substituted there), comments and blank lines dropped. A line
`sweep SWEEP.json` stands for that sweep's runs (harness/orchestration/sweep.py
expands it, each run into {out}/NAME.json), so a study of many similar runs
is a sweep file rather than hand-written lines. Exit 2 with one line naming
the file, the line and the key on a bad line or sweep file.
"""
import argparse
import os
import sys

from . import sweep

ROOT = sweep.ROOT


class JobsError(Exception):
    """A bad job file: 'FILE:LINE: what'."""


def expand(path):
    """The job lines of the file at path, its sweeps expanded, in order."""
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise JobsError(f"{path}: cannot be read ({e.strerror})")
    lines = []
    for number, line in enumerate(text.splitlines(), 1):
        words = line.split()
        if not words or words[0].startswith("#"):
            continue
        if words[0] == "sweep":
            if len(words) != 2:
                raise JobsError(f"{path}:{number}: expected `sweep FILE.json` (got {line.strip()})")
            try:
                lines += [r["line"] for r in sweep.load(os.path.join(ROOT, words[1]))]
            except sweep.SweepError as e:
                raise JobsError(f"{path}:{number}: {words[1]}: {e}")
        elif words[0] == "{mpcbench}":
            lines.append(line.strip())
        else:
            raise JobsError(f"{path}:{number}: a job line starts with {{mpcbench}} or `sweep` "
                            f"(got {words[0]})")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("file", nargs="?", default=os.path.join(ROOT, "configs", "reproduce.jobs"))
    args = parser.parse_args()
    try:
        lines = expand(args.file)
    except JobsError as e:
        print(f"jobs: {e}", file=sys.stderr)
        sys.exit(2)
    sys.stdout.write("".join(line + "\n" for line in lines))


if __name__ == "__main__":
    main()
