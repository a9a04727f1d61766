"""mpcbench's Python room: the scripts that run mpcbench many times and read what it wrote.

results        reading and writing result files (kind, schema, atomic writes, one-line errors)
sweep          a base config over axes of --set values, collected into one table
tune           each solver's stated grid on the tuning scenario, a stated rule, held-out scenarios
gate           short deterministic runs against committed thresholds
bench_compare  two Google Benchmark files side by side
jobs           the reproduce job list (configs/reproduce.jobs) with its sweep lines expanded

Each is run from the repository root as `python3 -m harness.orchestration.NAME`.
Names of solvers, cost terms and constraint families come from the result
files or from `mpcbench list --json`, never from here.
"""
