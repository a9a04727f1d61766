"""Fair tuning: per solver a stated grid on the tuning scenario, a stated rule, held-out scenarios.

Usage: python3 harness/orchestration tune FILE --mpcbench PATH --out DIR [--jobs N] [--update]

FILE is a tuning file (configs/tuning.json; configs/README.md, "Tuning"):
  {"base": "configs/circle.json", "set": ["duration_s=6", "plant.q_noise_std=0.0003"],
   "seeds": [1, 2, 3],
   "solvers": {"gd": {"set": ["solver.budget.iterations=8"],
                      "grid": {"solver.params.alpha": [0.0005, 0.001], ...}}, ...},
   "held_out": {"set": [...], "seeds": [4],
                "scenarios": {"omega-3": ["task.omega_rad_s=3"], ...}}}
Each solver's grid is a sweep (harness/orchestration/sweep.py: every combination of the
grid, once per seed, as plant.seed) into DIR/grid/SOLVER/. The rule picks,
among the grid points with no diverged run over the seeds, the one with the
lowest mean running cost (running_cost.mean, averaged over the seeds); a tie
goes to the first point in grid order; with no such point the solver keeps
its defaults. The choice is written as a config, DIR/tuned/SOLVER.json (the
solver's name, its set and the chosen values: a config fragment, every other
key at its default, the circle), and with --update to configs/tuned/SOLVER.json.
Then each held-out scenario is a sweep into DIR/held-out/NAME/: every solver
at its defaults and at its choice (its set applied to both), once per
held-out seed. DIR/tuning.json holds the grid points' results, the choices
and the held-out rows. Runs use the iterations budget, so the result is
deterministic given the seeds (timing fields aside, which it does not use).
Exit codes: 0 done; 1 a run failed; 2 a bad tuning file or argument: one line
`tune: FILE: KEY: what`, nothing run.
"""
import json
import os
import re
import sys

from . import results, sweep

ROOT = sweep.ROOT
TUNED_DIR = os.path.join(ROOT, "configs", "tuned")
RULE = ("among the grid points with no diverged run over the seeds, the lowest mean running cost "
        "(running_cost.mean averaged over the seeds); a tie goes to the first point in grid "
        "order; with no such point the defaults stay")
NAME = re.compile(r"^[A-Za-z0-9_-]+$")
SOLVER_KEYS = ("set", "grid")


class TuneError(Exception):
    """A bad tuning file: the key path and what is wrong with it."""


def need(ok, key, what):
    if not ok:
        raise TuneError(f"{key}: {what}")


def assignment(text):
    """'key.path=value' as (key, value): the value JSON, or a string when it is not JSON."""
    key, _, value = text.partition("=")
    try:
        return key, json.loads(value)
    except ValueError:
        return key, value


def check_sets(sets, key, prefix=None):
    need(isinstance(sets, list), key, "must be an array of \"key.path=value\" strings")
    for i, s in enumerate(sets):
        need(isinstance(s, str) and "=" in s and sweep.KEY_PATH.match(s.split("=", 1)[0]),
             f"{key}[{i}]", f"must be a \"key.path=value\" string (got {json.dumps(s)})")
        if prefix:
            need(s.startswith(prefix), f"{key}[{i}]", f"must set a {prefix}* key (got {s})")


def object_of(value, key, what):
    need(isinstance(value, dict) and value, key, f"must be a non-empty object of {what}")
    return value


def check(doc):
    """The tuning file, checked whole (its sweeps too); raises TuneError naming the key."""
    need(isinstance(doc, dict), "the document", "must be a JSON object")
    for key in doc:
        need(key in ("base", "set", "seeds", "solvers", "held_out"), key, "unknown key")
    need(isinstance(doc.get("base"), str), "base", "must be a config file's path")
    check_sets(doc.get("set", []), "set")
    sweep.check_seeds(doc.get("seeds"), "seeds")
    solvers = object_of(doc.get("solvers"), "solvers", "solver name to {set, grid}")
    for name, spec in solvers.items():
        key = f"solvers.{name}"
        need(NAME.match(name), key, "must be a solver's name (letters, digits, - and _)")
        need(isinstance(spec, dict), key, "must be an object {set, grid}")
        for k in spec:
            need(k in SOLVER_KEYS, f"{key}.{k}", "unknown key")
        check_sets(spec.get("set", []), f"{key}.set", prefix="solver.")
        grid = object_of(spec.get("grid"), f"{key}.grid",
                         "solver.params key path to an array of values")
        for g, values in grid.items():
            need(g.startswith("solver.params.") and sweep.KEY_PATH.match(g), f"{key}.grid.{g}",
                 "must be a solver.params.* key path")
            need(isinstance(values, list) and values, f"{key}.grid.{g}",
                 "must be a non-empty array")
    held = doc.get("held_out")
    need(isinstance(held, dict), "held_out", "must be an object {set, seeds, scenarios}")
    for k in held:
        need(k in ("set", "seeds", "scenarios"), f"held_out.{k}", "unknown key")
    check_sets(held.get("set", []), "held_out.set")
    sweep.check_seeds(held.get("seeds"), "held_out.seeds")
    scenarios = object_of(held.get("scenarios"), "held_out.scenarios",
                          "name to an array of \"key.path=value\" strings")
    for name, sets in scenarios.items():
        need(NAME.match(name), f"held_out.scenarios.{name}",
             "must be a name of letters, digits, - and _")
        check_sets(sets, f"held_out.scenarios.{name}")
    # The sweeps they make, checked before anything runs (the base, the values).
    for name in solvers:
        expanded(grid_sweep(doc, name), f"solvers.{name}")
    for name in scenarios:
        expanded(held_out_sweep(doc, name, {s: {} for s in solvers}), f"held_out.scenarios.{name}")
    return doc


def expanded(doc, key):
    try:
        checked = sweep.check(doc)
        return checked, sweep.expand(checked)
    except sweep.SweepError as e:
        raise TuneError(f"{key}: {e}")


def default_setting(doc, name):
    """A solver at its defaults: its name and its set (the budget), as key path to value."""
    return {"solver.name": name, **dict(assignment(s) for s in doc["solvers"][name].get("set", []))}


def grid_sweep(doc, name):
    return {"base": doc["base"],
            "set": doc.get("set", []) + [f"{k}={sweep.set_text(v)}"
                                         for k, v in default_setting(doc, name).items()],
            "axes": doc["solvers"][name]["grid"], "seeds": doc["seeds"]}


def held_out_sweep(doc, scenario, chosen):
    """One held-out scenario's sweep: each solver at its defaults and at its choice."""
    settings = []
    for name, values in chosen.items():
        settings.append(default_setting(doc, name))
        if values:
            settings.append({**default_setting(doc, name), **values})
    held = doc["held_out"]
    return {"base": doc["base"], "set": held.get("set", []) + held["scenarios"][scenario],
            "axes": {"setting": settings}, "seeds": held["seeds"], "columns": ["solver"]}


def table(out_dir):
    return results.read(os.path.join(out_dir, "sweep.json"), "sweep")


def outcome(row):
    return {"seed": row.get(sweep.SEED_KEY), "status": row["status"],
            "running_cost": row["running_cost.mean"],
            "tracking_rms_mm": row["tracking_error_mm.rms"]}


def choose(grid, rows):
    """(points, the index chosen or None) from a grid sweep's rows, by RULE."""
    points = {}
    for row in rows:
        values = {k: row[k] for k in grid}
        points.setdefault(json.dumps(values), {"values": values, "seeds": []})["seeds"].append(
            outcome(row))
    points = list(points.values())
    for p in points:
        costs = [s["running_cost"] for s in p["seeds"]]
        p["stable"] = all(s["status"] == "ok" for s in p["seeds"]) and None not in costs
        p["mean_running_cost"] = sum(costs) / len(costs) if p["stable"] else None
    stable = [i for i, p in enumerate(points) if p["stable"]]
    best = min(stable, key=lambda i: points[i]["mean_running_cost"]) if stable else None
    return points, best


def nested(setting):
    """Key paths to value as one nested JSON object (a config fragment)."""
    doc = {}
    for key, value in setting.items():
        node = doc
        *path, last = key.split(".")
        for part in path:
            node = node.setdefault(part, {})
        node[last] = value
    return doc


def write_json(path, doc):
    """A config (an input of mpcbench, so no kind): written whole."""
    results.write_text(path, json.dumps(doc, indent=2) + "\n")


def committed(name, config):
    path = os.path.join(TUNED_DIR, f"{name}.json")
    try:
        with open(path) as f:
            return json.load(f) == config
    except (OSError, ValueError):
        return False


def tune(doc, source, mpcbench, out, jobs, update):
    solvers, chosen = {}, {}
    for name, spec in doc["solvers"].items():
        grid_doc, runs = expanded(grid_sweep(doc, name), f"solvers.{name}")
        grid_dir = os.path.join(out, "grid", name)
        sweep.run_sweep(grid_doc, runs, source, mpcbench, grid_dir, jobs)
        points, best = choose(spec["grid"], table(grid_dir)["rows"])
        chosen[name] = points[best]["values"] if best is not None else {}
        config = nested({**default_setting(doc, name), **chosen[name]})
        write_json(os.path.join(out, "tuned", f"{name}.json"), config)
        if update:
            write_json(os.path.join(TUNED_DIR, f"{name}.json"), config)
        solvers[name] = {"grid": spec["grid"], "points": points, "chosen": best,
                         "default": default_setting(doc, name), "config": config,
                         "committed": committed(name, config)}
        print(f"tune: {name}: " + (f"chose {json.dumps(chosen[name])}, mean running cost "
                                   f"{points[best]['mean_running_cost']:.6g}" if best is not None
                                   else "no stable grid point; the defaults stay"))
    held_out = {}
    for scenario in doc["held_out"]["scenarios"]:
        held_doc, runs = expanded(held_out_sweep(doc, scenario, chosen),
                                  f"held_out.scenarios.{scenario}")
        held_dir = os.path.join(out, "held-out", scenario)
        sweep.run_sweep(held_doc, runs, source, mpcbench, held_dir, jobs)
        rows = held_out[scenario] = []
        for row in table(held_dir)["rows"]:
            tuned = len(row["setting"]) > len(default_setting(doc, row["solver"]))
            rows.append({"solver": row["solver"], "setting": "tuned" if tuned else "default",
                         **outcome(row)})
    results.write(os.path.join(out, "tuning.json"),
                  {"file": source, "rule": RULE, "base": doc["base"], "set": doc.get("set", []),
                   "seeds": doc["seeds"], "held_out_set": doc["held_out"].get("set", []),
                   "held_out_seeds": doc["held_out"]["seeds"],
                   "held_out_scenarios": doc["held_out"]["scenarios"],
                   "solvers": solvers, "held_out": held_out}, "tuning")
    print(f"tune: wrote {os.path.join(out, 'tuning.json')}")


def main():
    parser = sweep.runner_parser(__doc__, "tuning")
    parser.add_argument("--update", action="store_true",
                        help="also write the choices to configs/tuned/SOLVER.json")
    args = parser.parse_args()
    try:
        doc = check(sweep.read(args.file))
    except (TuneError, sweep.SweepError) as e:
        print(f"tune: {args.file}: {e}", file=sys.stderr)
        sys.exit(2)
    sweep.check_arguments("tune", args)
    tune(doc, args.file, args.mpcbench, args.out, args.jobs, args.update)


if __name__ == "__main__":
    main()
