"""configs/README.md's generated tables, written from mpcbench's own tables.

Usage: python3 harness/orchestration readme --mpcbench BUILD/mpcbench [--check] [README]

Between the markers <!-- NAME:begin --> and <!-- NAME:end --> the README holds
what `mpcbench list --markdown NAME` prints, for every NAME mpcbench has
(`mpcbench list --help` names them); this writes them there (the README's other
text is kept as it is), or with --check exits 1 naming each block that
differs. The unit test ReadmeTables.* fails until the README is written.
Exit 2 with one line on a missing binary, file or marker, or a block whose
name mpcbench has no table for.
"""
import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class ReadmeError(Exception):
    """A missing binary, file or marker: one line."""


def generated(mpcbench, name):
    try:
        return subprocess.run([mpcbench, "list", "--markdown", name], capture_output=True,
                              text=True, check=True).stdout
    except OSError as e:
        raise ReadmeError(f"--mpcbench {mpcbench}: cannot run ({e.strerror})") from e
    except subprocess.CalledProcessError as e:
        raise ReadmeError(f"--mpcbench {mpcbench}: `list --markdown {name}` failed: "
                          f"{e.stderr.strip()}") from e


def blocks(text):
    """The names of the generated blocks in text, in their order."""
    return re.findall(r"^<!-- ([a-z0-9-]+):begin -->$", text, re.MULTILINE)


def span(text, path, name):
    """Where NAME's block lies in text: the indices after its begin marker and of its end."""
    begin, end = f"<!-- {name}:begin -->\n", f"<!-- {name}:end -->"
    i, j = text.find(begin), text.find(end)
    if i < 0 or j < i:
        raise ReadmeError(f"{path}: no {begin.strip()} ... {end} markers")
    return i + len(begin), j


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("readme", nargs="?", default=os.path.join(ROOT, "configs", "README.md"))
    parser.add_argument("--mpcbench", required=True, help="the mpcbench binary")
    parser.add_argument("--check", action="store_true", help="exit 1 if a block differs")
    args = parser.parse_args()
    try:
        try:
            with open(args.readme) as f:
                text = f.read()
        except OSError as e:
            raise ReadmeError(f"{args.readme}: cannot be read ({e.strerror})") from e
        new, stale = text, []
        names = blocks(text)
        if not names:
            raise ReadmeError(f"{args.readme}: no <!-- NAME:begin --> markers")
        for name in names:
            block = generated(args.mpcbench, name)
            i, j = span(new, args.readme, name)
            if new[i:j] != block:
                stale.append(name)
                new = new[:i] + block + new[j:]
    except ReadmeError as e:
        print(f"readme: {e}", file=sys.stderr)
        return 2
    if args.check:
        for name in stale:
            print(f"{args.readme}: the {name} block differs from mpcbench's tables", file=sys.stderr)
        return 1 if stale else 0
    if new != text:
        tmp = f"{args.readme}.tmp.{os.getpid()}"
        with open(tmp, "w") as f:
            f.write(new)
        os.replace(tmp, args.readme)
    print(f"{args.readme}: " + (", ".join(stale) + " written" if stale else "up to date"))
    return 0
