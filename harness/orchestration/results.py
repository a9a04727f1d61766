"""Result files: what each is ("kind"), its layout's version ("schema"), read and written whole.

mpcbench writes the kinds run, solve and soak (harness/app/output.h, kResultSchemas;
`mpcbench list --json` prints them as result_kinds); the scripts here write
sweep (sweep.json) and tuning (tuning.json). A reader names the kind it
expects and gets the document or a one-line ResultError naming the file and
the key; a file of another kind, without one or of another schema is refused,
never read by guessing from its keys.
"""
import gzip
import json
import os
import subprocess

# kind -> schema this code reads and writes; the first three must equal
# mpcbench's (tests/results_test.py compares them with `mpcbench list --json`).
SCHEMAS = {"run": 1, "solve": 1, "soak": 1, "sweep": 1, "tuning": 1}


class ResultError(Exception):
    """A result file that cannot be used: the message is 'PATH: KEY: what'."""


def check(doc, kind, path):
    """doc itself, once it is an object of this kind (or of one of the tuple's kinds) and
    its schema; else ResultError."""
    kinds = kind if isinstance(kind, tuple) else (kind,)
    for k in kinds:
        if k not in SCHEMAS:
            raise ValueError(f"no result kind {k!r}")
    expected = " or ".join(f'"{k}"' for k in kinds)
    if not isinstance(doc, dict):
        raise ResultError(f"{path}: not a result file (not a JSON object)")
    if "kind" not in doc:
        raise ResultError(f"{path}: kind: missing (expected {expected}; not a result file, or "
                          "one from before result files carried their kind)")
    if doc["kind"] not in kinds:
        raise ResultError(f"{path}: kind: is {json.dumps(doc['kind'])}, expected {expected}")
    kind = doc["kind"]
    schema = doc.get("schema")
    if isinstance(schema, bool) or schema != SCHEMAS[kind]:
        raise ResultError(f"{path}: schema: is {json.dumps(schema)}, this code reads "
                          f"{SCHEMAS[kind]} (regenerate the file)")
    return doc


def read(path, kind):
    """The result file at path (FILE.json or gzipped FILE.json.gz), checked to be of kind
    (a kind, or a tuple of the kinds accepted: the document's "kind" says which)."""
    try:
        with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
            doc = json.load(f)
    except OSError as e:
        raise ResultError(f"{path}: cannot be read ({e.strerror or e})")
    except (ValueError, RecursionError) as e:  # RecursionError: nesting too deep
        raise ResultError(f"{path}: not valid JSON ({e})")
    return check(doc, kind, path)


def stamped(doc, kind):
    """A new document: kind and schema first, then doc's keys."""
    if kind not in SCHEMAS:
        raise ValueError(f"no result kind {kind!r}")
    return {"kind": kind, "schema": SCHEMAS[kind], **doc}


def write_text(path, text):
    """Writes text to path whole: a temporary beside it, then renamed over it."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    tmp = f"{path}.tmp.{os.getpid()}"
    try:
        with open(tmp, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write(path, doc, kind):
    """A result file of kind (stamped), written atomically, indented as mpcbench's."""
    write_text(path, json.dumps(stamped(doc, kind), indent=2) + "\n")


def lookup(doc, path):
    """The value at a dotted key path (list items by index), None if there is none."""
    value = doc
    for part in path.split("."):
        if isinstance(value, list) and part.isdigit() and int(part) < len(value):
            value = value[int(part)]
        elif isinstance(value, dict) and part in value:
            value = value[part]
        else:
            return None
    return value


def catalogue(mpcbench):
    """`mpcbench list --json`: solvers with their roles, tasks, providers, scenarios,
    cost terms, constraint families, models and result kinds."""
    try:
        out = subprocess.run([mpcbench, "list", "--json"], capture_output=True, text=True,
                             check=True).stdout
        return json.loads(out)
    except (OSError, subprocess.CalledProcessError, ValueError) as e:
        raise ResultError(f"{mpcbench} list --json: {e}")


def with_role(solvers, role):
    """The names among {name: roles} (or [{"name", "roles"}]) that have role, in order."""
    items = solvers.items() if isinstance(solvers, dict) else (
        (s["name"], s["roles"]) for s in solvers)
    return [name for name, roles in items if role in roles]
