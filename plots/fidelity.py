"""REPORT.md's fidelity section: every parameter of the runs with its value and
its source, and the headline metrics of the authors' OCP (the default) beside
the suite's OCP before it followed them (runs labelled `suite-v1`), and ADAM
without its epsilon (label `adam-eps0`).

Values come from the result files (the resolved config every metrics file
records); sources are the three of configs/paper-setup.md.
"""

from common import PAPER_SOLVERS

PAPER, AUTHORS, SUITE = "paper", "authors' code", "suite"

WEIGHTS = object()  # PARAMETERS' place for the OCP's weights (_weight_rows)


# (what, how to read it from a metrics file, source); a reader returns a value or None.
def _cfg(*path):
    def read(m):
        v = m["config"]
        for p in path:
            if not isinstance(v, dict) or p not in v:
                return None
            v = v[p]
        return v
    return read


PARAMETERS = [
    ("control rate", lambda m: f"{1 / m['plant_timestep_s']:g} Hz", PAPER),
    ("AGD iterations per cycle", lambda m: m["budget"]["iterations"], PAPER),
    ("dynamics model", lambda m: m["config"]["model"].rsplit("/", 1)[-1], AUTHORS),
    ("tracked site", _cfg("ee_site"), AUTHORS),
    ("horizon N", _cfg("ocp", "horizon"), AUTHORS),
    ("OCP dt (s)", _cfg("ocp", "dt_s"), AUTHORS),
    ("integrator of the OCP", lambda m: "semi-implicit Euler", AUTHORS),
    WEIGHTS,  # a row per key of the run's ocp.weights, whatever terms it has
    ("q0 (rad), also the regularisation reference", _cfg("initial_q"), AUTHORS),
    ("circle start p_des (m)", _cfg("task", "center_m"), AUTHORS),
    ("circle radius (m)", _cfg("task", "radius_m"), AUTHORS),
    ("circle rate (rad/s)", _cfg("task", "omega_rad_s"), AUTHORS),
    ("circle start (s)", _cfg("task", "start_s"), AUTHORS),
    ("weight and target schedule", _cfg("task", "schedule"), AUTHORS),
    ("scored window (s)", lambda m: m["scored_window_s"], AUTHORS),
    ("ADAM alpha", _cfg("solver", "params", "alpha"), AUTHORS),
    ("ADAM beta1, beta2",
     lambda m: [m["config"]["solver"]["params"].get("adam_beta1"),
                m["config"]["solver"]["params"].get("adam_beta2")], AUTHORS),
    ("ADAM epsilon (theirs: none)", _cfg("solver", "params", "adam_eps"), SUITE),
    ("ADAM moments carried across cycles", lambda m: not m["config"]["solver"]["params"].get(
        "reset_moments", False), AUTHORS),
    ("warm-up iterations from u = g(q0)", _cfg("solver", "warmup_iterations"), AUTHORS),
    ("warm-up tolerance", _cfg("solver", "warmup_tolerance"), SUITE),
    ("feedback gains applied", _cfg("solver", "feedback"), AUTHORS),
    ("dynamics provider (exact derivatives)", _cfg("provider"), SUITE),
    ("plant", lambda m: f"MuJoCo, Euler at {m['plant_timestep_s'] * 1000:g} ms", SUITE),
    ("plant contacts", lambda m: "floor only; links collide with nothing else", SUITE),
    ("torque limits applied by the plant", lambda m: "the model's ctrlrange", SUITE),
]


def _show(v):
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list):
        return "(" + ", ".join(_show(x) for x in v) + ")"
    return str(v)


def _label(m):
    return m["config"].get("label", "")


def _run(runs, scenario, solver, label):
    """The paper-budget run (iterations mode) of solver on scenario with that label, or None."""
    for m in runs.values():
        if (m["scenario"] == scenario and m["solver"] == solver and _label(m) == label
                and m["budget"]["mode"] == "iterations"):
            return m
    return None


def _per_iteration_us(m):
    """The run's per-iteration slope when it has one, else its mean time per iteration."""
    fit = m.get("per_iteration_fit")
    if isinstance(fit, dict) and fit.get("per_iteration_us") is not None:
        return fit["per_iteration_us"]
    return m["time_per_iteration"]["mean_us"]


def _pushes(m):
    if m is None or "pushes" not in m:
        return None
    pushes = m["pushes"]
    recovered = [p for p in pushes if p["recovered"]]
    slowest = max((p["recovery_time_s"] for p in recovered), default=None)
    peak = max(p["peak_deviation_mm"] for p in pushes) if pushes else None
    text = f"{len(recovered)} of {len(pushes)} recovered"
    if slowest is not None:
        text += f", slowest {slowest:.3g} s"
    if peak is not None:
        text += f", peak deviation {peak:.4g} mm"
    return text


def _headline(runs, label):
    """{metric: text} of one OCP variant, from its four paper-budget runs."""
    out = {}
    agd, ddp = PAPER_SOLVERS
    circle = {s: _run(runs, "circle", s, label) for s in PAPER_SOLVERS}
    dist = {s: _run(runs, "disturbance", s, label) for s in PAPER_SOLVERS}
    for s in PAPER_SOLVERS:
        m = circle[s]
        out[f"tracking rms, circle, {s} (mm)"] = (
            None if m is None else f"{m['tracking_error_mm']['rms']:.4g}")
        out[f"running cost mean, circle, {s}"] = (
            None if m is None else f"{m['running_cost']['mean']:.4g}")
    if circle[agd] and circle[ddp]:
        a, d = _per_iteration_us(circle[agd]), _per_iteration_us(circle[ddp])
        out["time per iteration AGD / DDP, circle"] = f"{a / d:.3f} ({a:.3g} / {d:.3g} us)"
    else:
        out["time per iteration AGD / DDP, circle"] = None
    for s in PAPER_SOLVERS:
        m = dist[s]
        out[f"tracking rms with pushes, {s} (mm)"] = (
            None if m is None else f"{m['tracking_error_mm']['rms']:.4g}")
        out[f"pushes, {s}"] = _pushes(m)
    return out


def _weight_rows(m):
    """(what, reader, source) of each OCP weight the run's resolved config holds."""
    weights = m["config"].get("ocp", {}).get("weights", {})
    return [(f"OCP weight `{key}`", _cfg("ocp", "weights", key), AUTHORS) for key in weights]


def section(runs):
    """The fidelity section as blocks of REPORT.md (paragraphs and tables), or []
    when the main circle AGD run is missing."""
    main = _run(runs, "circle", PAPER_SOLVERS[0], "")
    if main is None:
        return []
    rows = ["| parameter | value | source |", "|---|---|---|"]
    rows += [f"| {what} | {_show(read(main))} | {source} |"
             for row in PARAMETERS for what, read, source in
             (_weight_rows(main) if row is WEIGHTS else [row])]
    ddp = _run(runs, "circle", PAPER_SOLVERS[1], "")
    if ddp is not None:
        rows.append(f"| DDP iterations per cycle | {ddp['budget']['iterations']} | {PAPER} |")
    blocks = ["## Fidelity to the authors' setup",
              "Every parameter of the main runs (read from `circle-agd`'s resolved config), its "
              "value and its source (configs/paper-setup.md: the paper's text, the authors' code, "
              "or this suite's own choice where they give none).",
              "\n".join(rows)]
    if _run(runs, "circle", PAPER_SOLVERS[0], "suite-v1") is not None:
        new_h, old_h = _headline(runs, ""), _headline(runs, "suite-v1")
        rows = ["| metric | suite-v1 (before) | authors' OCP (now) |", "|---|---|---|"]
        rows += [f"| {key} | {_show(old_h.get(key))} | {_show(value)} |"
                 for key, value in new_h.items()]
        blocks += ["What following the authors changed: the headline metrics at the paper's "
                   "budgets (AGD 8, DDP 2 iterations per cycle), one run each, under the suite's "
                   "OCP before it followed the authors (label `suite-v1`: the Menagerie inertials "
                   "of `iiwa14.xml`, the site 5 cm further along the tool, no tracking before the "
                   "start, each node in the phase of its own time, the terminal target at t + N dt, "
                   "terminal state weight 0.01) and under the authors' OCP (the default).",
                   "\n".join(rows)]
    eps0 = _run(runs, "circle", PAPER_SOLVERS[0], "adam-eps0")
    if eps0 is not None:
        rows = ["| adam_eps | tracking rms mm | running cost mean | warm-up cost | status |",
                "|---|---|---|---|---|"]
        rows += [f"| {_show(m['config']['solver']['params'].get('adam_eps'))} "
                 f"| {m['tracking_error_mm']['rms']:.6g} | {m['running_cost']['mean']:.6g} "
                 f"| {_show(m['warmup'].get('cost'))} | {m['status']} |" for m in (main, eps0)]
        blocks += ["ADAM's epsilon: the authors' ADAM has none; this suite adds "
                   f"{_show(main['config']['solver']['params'].get('adam_eps'))} to sqrt(v_hat). "
                   "The circle with AGD at 8 iterations, both ways:", "\n".join(rows)]
    return blocks
