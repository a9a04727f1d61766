"""What the Python scripts that read a JSON file promise on bad input, checked the same way
for each: one line `PROG: FILE: KEY: what` on stderr, exit 2, nothing written."""
import json
import os
import subprocess
import sys
import tempfile


def check_bad_files(test, command, prog, cases):
    """Runs command (a list: the program and its first arguments) on each (document or raw
    text, expected part of the message) of cases."""
    with tempfile.TemporaryDirectory() as tmp:
        for doc, expected in cases:
            path = os.path.join(tmp, "bad.json")
            with open(path, "w") as f:
                f.write(doc if isinstance(doc, str) else json.dumps(doc))
            out = os.path.join(tmp, "out")
            r = subprocess.run([sys.executable, *command, path, "--mpcbench", sys.executable,
                                "--out", out], capture_output=True, text=True)
            test.assertEqual(r.returncode, 2, r.stderr)
            test.assertTrue(r.stderr.startswith(f"{prog}: {path}: "), r.stderr)
            test.assertIn(expected, r.stderr)
            test.assertEqual(r.stderr.count("\n"), 1, r.stderr)
            test.assertFalse(os.path.exists(out), expected)
