#!/usr/bin/python3
"""Fuzz loop for the files the suite reads in Python: the gate file, the sweep file.

Usage: file_fuzz.py [--seconds S] [--seed N] [--artifacts DIR] [TARGET ...]

The loaders are Python, out of libFuzzer's reach, so this loop does what a
fuzz target would, for each TARGET of TARGETS (default: all of them): it
first replays every file of tests/fuzz/corpus/TARGET (the seeds and each
input that once crashed the loader), then for S seconds mutates them,
structurally (a value replaced by another type, a huge integer, a key
dropped, deep nesting, an array repeated) and byte-wise, and loads each. A
file must load or be rejected as the tool rejects it (one line naming the
problem); any other exception, or a load slower than 10 s, is a crash, saved
to DIR/TARGET once per distinct cause. Prints the executions and crashes per
target; exits 1 on a crash, 0 otherwise. `--seconds 0` only replays.
"""
import argparse
import contextlib
import io
import json
import os
import random
import resource
import signal
import sys
import tempfile
import time
import traceback

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)
from harness.orchestration import gate, sweep  # noqa: E402

# Values that have broken loaders: other types, numbers past float's range,
# bools where integers go, NUL bytes in paths.
ODD_VALUES = [None, True, False, 0, -1, 0.5, 1e308, 10**400, -10**400, "", "\u0000",
              "../Makefile", [], {}, [[]], {"": None}, "x" * 1000]
DEEP = "\u0001deep\u0001"  # a placeholder for nesting
LOAD_LIMIT_S = 10


class Slow(Exception):
    """A load that took longer than LOAD_LIMIT_S."""


def load_gate(path):
    """harness/orchestration/gate.py's load_gate: a rejection is its exit 2 with one line."""
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err):
            gate.load_gate(path)
    except SystemExit as e:
        message = err.getvalue()
        if e.code == 2 and message.startswith("gate: ") and message.count("\n") == 1:
            return None
        return f"exit {e.code} with stderr {message!r}"
    return None


def load_sweep(path):
    """harness/orchestration/sweep.py's load: a rejection is a one-line SweepError."""
    try:
        sweep.load(path)
    except sweep.SweepError as e:
        return None if "\n" not in str(e) else f"a message of several lines: {str(e)!r}"
    return None


# A target: its loader, returning None when the file loads or is rejected as
# the tool rejects it. Its corpus is tests/fuzz/corpus/NAME.
TARGETS = {"gate": load_gate, "sweep": load_sweep}


def on_alarm(signum, frame):
    raise Slow(f"the load took over {LOAD_LIMIT_S} s")


def check(load, path):
    """None when the file loads or is rejected properly; else what went wrong."""
    signal.alarm(LOAD_LIMIT_S)
    try:
        return load(path)
    except Exception:  # noqa: BLE001  (any other exception is the finding)
        return traceback.format_exc()
    finally:
        signal.alarm(0)


def paths(doc):
    """Every (container, key) in a parsed document."""
    items = (doc.items() if isinstance(doc, dict) else
             enumerate(doc) if isinstance(doc, list) else [])
    for key, value in list(items):
        yield doc, key
        yield from paths(value)


def mutate_structure(rng, text):
    try:
        doc = json.loads(text)
    except (ValueError, RecursionError):
        return None
    spots = list(paths(doc))
    if not spots:
        return json.dumps(rng.choice(ODD_VALUES))
    container, key = rng.choice(spots)
    roll = rng.random()
    if roll < 0.15 and isinstance(container, dict):
        del container[key]
    elif roll < 0.25:
        # Nesting deeper than Python's recursion limit, spliced in as text
        # (json.dumps itself would not get that deep).
        container[key] = DEEP
        return json.dumps(doc).replace(json.dumps(DEEP), "[" * 5000 + "]" * 5000)
    elif roll < 0.35 and isinstance(container[key], list):
        # An array many times over: sizes that multiply (a sweep's grid).
        container[key] = container[key] * rng.choice([10, 100, 1000])
    else:
        container[key] = rng.choice(ODD_VALUES)
    return json.dumps(doc)


def mutate_bytes(rng, text, others):
    data = bytearray(text.encode())
    for _ in range(rng.randint(1, 4)):
        roll = rng.random()
        at = rng.randrange(len(data) + 1)
        if roll < 0.3 and data:
            del data[at:at + rng.randint(1, 16)]
        elif roll < 0.6:
            data[at:at] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 8)))
        elif roll < 0.8:
            data[at:at] = rng.choice([b"{", b"}", b"[", b"]", b'"', b",", b":", b"1e999", b"-0"])
        else:
            other = rng.choice(others).encode()
            start = rng.randrange(len(other) + 1)
            data[at:at] = other[start:start + rng.randint(1, 64)]
    return data.decode("utf-8", errors="replace")


def fuzz(target, seconds, rng, artifacts):
    """Replays the target's corpus, then mutates it for `seconds`; returns (runs, crashes)."""
    load = TARGETS[target]
    corpus = os.path.join(ROOT, "tests", "fuzz", "corpus", target)
    seeds = []
    for name in sorted(os.listdir(corpus)):
        with open(os.path.join(corpus, name), encoding="utf-8", errors="replace") as f:
            seeds.append((name, f.read()))
    if not seeds:
        print(f"file_fuzz: no inputs in {corpus}", file=sys.stderr)
        sys.exit(2)

    crashes = {}  # the last traceback line (the cause) -> the input
    runs = 0
    with tempfile.TemporaryDirectory() as workdir:
        path = os.path.join(workdir, target + ".json")

        def run(name, text):
            nonlocal runs
            with open(path, "w", encoding="utf-8", errors="surrogatepass") as f:
                f.write(text)
            runs += 1
            failure = check(load, path)
            if failure is None:
                return
            cause = failure.strip().splitlines()[-1]
            if cause not in crashes:
                crashes[cause] = text
                print(f"file_fuzz: {target}: CRASH on {name}: {cause}\n{failure}",
                      file=sys.stderr)

        for name, text in seeds:
            run(name, text)
        texts = [text for _, text in seeds]
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            base = rng.choice(texts)
            mutated = mutate_structure(rng, base) if rng.random() < 0.5 else None
            if mutated is None:
                mutated = mutate_bytes(rng, base, texts)
            run("a mutation", mutated)

    if crashes:
        directory = os.path.join(artifacts, target)
        os.makedirs(directory, exist_ok=True)
        for i, (cause, text) in enumerate(crashes.items()):
            artifact = os.path.join(directory, f"crash-{i}.json")
            with open(artifact, "w", encoding="utf-8", errors="surrogatepass") as f:
                f.write(text)
            print(f"file_fuzz: {target}: {cause}: input in {artifact}", file=sys.stderr)
    print(f"file_fuzz: {target}: {runs} executions in {seconds:g} s, {len(crashes)} crashes")
    return runs, len(crashes)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("targets", nargs="*", help=f"of {', '.join(TARGETS)} (default: all)")
    parser.add_argument("--seconds", type=float, default=20, help="per target")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--artifacts", default=os.path.join(tempfile.gettempdir(), "file-fuzz"))
    args = parser.parse_args()
    for target in args.targets:
        if target not in TARGETS:
            parser.error(f"unknown target {target!r} (valid: {', '.join(TARGETS)})")
    # A mutation that makes a loader build something huge fails as a
    # MemoryError (a crash, reported) instead of taking the machine's memory.
    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
    signal.signal(signal.SIGALRM, on_alarm)
    rng = random.Random(args.seed)
    crashed = [t for t in args.targets or TARGETS if fuzz(t, args.seconds, rng, args.artifacts)[1]]
    sys.exit(1 if crashed else 0)


if __name__ == "__main__":
    main()
