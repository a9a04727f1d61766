"""The package's one entry point: python3 harness/orchestration COMMAND ARGS... (from any
directory), or python3 -m harness.orchestration COMMAND ARGS... (from the repository root).

COMMAND is sweep, tune, gate, bench_compare, jobs or readme; each prints its own --help."""
import importlib
import os
import sys

COMMANDS = ("sweep", "tune", "gate", "bench_compare", "jobs", "readme")


def main():
    if len(sys.argv) < 2 or sys.argv[1] not in COMMANDS:
        got = f" (got {sys.argv[1]})" if len(sys.argv) > 1 else ""
        print(f"orchestration: expected a command: {', '.join(COMMANDS)}{got}", file=sys.stderr)
        sys.exit(2)
    if not __package__:  # run as a directory: the package is not importable yet
        sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(
            os.path.abspath(__file__)))))
    command = sys.argv.pop(1)
    sys.argv[0] = command
    module = importlib.import_module(f"harness.orchestration.{command}")
    sys.exit(module.main())


if __name__ == "__main__":
    main()
