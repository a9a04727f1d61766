#!/usr/bin/python3
"""Fuzz loop for the gate file: harness/gate.py's load_gate on mutated files.

Usage: gate_fuzz.py [--seconds S] [--seed N] [--artifacts DIR] [CORPUS_DIR ...]

gate.py is Python, out of libFuzzer's reach, so this loop does what a fuzz
target would: it first replays every file of the corpus directories
(default tests/fuzz/corpus/gate: the seeds and each input that once crashed
the loader), then for S seconds mutates them, structurally (a value replaced
by another type, a huge integer, a key dropped, deep nesting) and byte-wise,
and calls load_gate on each. A gate file must load, or end in gate's own exit
2 with one line naming the problem; any other exception is a crash, saved to
the artifacts directory once per distinct cause. Prints the executions and
the crashes; exits 1 on a crash, 0 otherwise. `--seconds 0` only replays.
"""
import argparse
import contextlib
import io
import json
import os
import random
import sys
import tempfile
import time
import traceback

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "harness"))
import gate  # noqa: E402  (harness/ is not a package)

# Values that have broken loaders: other types, numbers past float's range,
# bools where integers go, NUL bytes in paths.
ODD_VALUES = [None, True, False, 0, -1, 0.5, 1e308, 10**400, -10**400, "", "\u0000",
              "../Makefile", [], {}, [[]], {"": None}, "x" * 1000]
DEEP = "\u0001deep\u0001"  # a placeholder for nesting


def check(path):
    """None when load_gate accepts the file or rejects it as gate does; else the traceback."""
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err):
            gate.load_gate(path)
    except SystemExit as e:
        message = err.getvalue()
        if e.code == 2 and message.startswith("gate: ") and message.count("\n") == 1:
            return None
        return f"exit {e.code} with stderr {message!r}"
    except Exception:  # noqa: BLE001  (any other exception is the finding)
        return traceback.format_exc()
    return None


def paths(doc):
    """Every (container, key) in a parsed document."""
    items = doc.items() if isinstance(doc, dict) else enumerate(doc) if isinstance(doc, list) else []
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("corpus", nargs="*",
                        default=[os.path.join(ROOT, "tests", "fuzz", "corpus", "gate")])
    parser.add_argument("--seconds", type=float, default=20)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--artifacts", default=os.path.join(tempfile.gettempdir(), "gate-fuzz"))
    args = parser.parse_args()

    seeds = []
    for directory in args.corpus:
        for name in sorted(os.listdir(directory)):
            with open(os.path.join(directory, name), encoding="utf-8", errors="replace") as f:
                seeds.append((name, f.read()))
    if not seeds:
        print("gate_fuzz: no inputs in " + ", ".join(args.corpus), file=sys.stderr)
        sys.exit(2)

    rng = random.Random(args.seed)
    crashes = {}  # the last traceback line (the cause) -> the input
    runs = 0
    with tempfile.TemporaryDirectory() as workdir:
        path = os.path.join(workdir, "gate.json")

        def run(name, text):
            nonlocal runs
            with open(path, "w", encoding="utf-8", errors="surrogatepass") as f:
                f.write(text)
            runs += 1
            failure = check(path)
            if failure is None:
                return
            cause = failure.strip().splitlines()[-1]
            if cause not in crashes:
                crashes[cause] = text
                print(f"gate_fuzz: CRASH on {name}: {cause}\n{failure}", file=sys.stderr)

        for name, text in seeds:
            run(name, text)
        texts = [text for _, text in seeds]
        end = time.monotonic() + args.seconds
        while time.monotonic() < end:
            base = rng.choice(texts)
            mutated = mutate_structure(rng, base) if rng.random() < 0.5 else None
            if mutated is None:
                mutated = mutate_bytes(rng, base, texts)
            run("a mutation", mutated)

    if crashes:
        os.makedirs(args.artifacts, exist_ok=True)
        for i, (cause, text) in enumerate(crashes.items()):
            artifact = os.path.join(args.artifacts, f"crash-{i}.json")
            with open(artifact, "w", encoding="utf-8", errors="surrogatepass") as f:
                f.write(text)
            print(f"gate_fuzz: {cause}: input in {artifact}", file=sys.stderr)
    print(f"gate_fuzz: {runs} executions in {args.seconds:g} s, {len(crashes)} crashes")
    sys.exit(1 if crashes else 0)


if __name__ == "__main__":
    main()
