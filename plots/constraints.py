#!/usr/bin/python3
"""The constrained scenarios: REPORT.md's section and the torque figure.

Usage: constraints.py RUN.json [...] --out OUT_STEM
Draws, per run of the torque-limited scenario (label `torque-limited`), the
torque of its constrained joint against time, with the limit: the joint
whose limit the runs come closest to or cross, the largest |torque| / limit
over every run. The solvers and the limits come from the result files (each
one's resolved config, `constraints.torque.limits_nm`) and the CSVs beside
them (the applied torque: the commanded one unless the plant clamped it to
the motor's ctrlrange, wider than the scenario's limits).
"""
import argparse
import os

from common import fail, is_reference, plt, read_csv, read_result, save, solver_color, solver_label

LABEL = "torque-limited"


def torque_runs(runs):
    """[(name, metrics)] of the torque-limited scenario, in name order."""
    return sorted((name, m) for name, m in runs.items()
                  if m["config"].get("label") == LABEL)


def _limits(m):
    torque = m["config"].get("constraints", {}).get("torque", {})
    if not torque.get("enabled"):
        return None
    return torque["limits_nm"]


def _budget(m):
    b = m["budget"]
    if is_reference(m):
        return f"to tol {b['tolerance']:g}"
    if b["mode"] == "equal_compute":
        return f"equal compute ({b['iterations']} it)"
    return f"{b['iterations']} it"


def _num(x, digits=4):
    return "—" if x is None else f"{x:.{digits}g}"


def section(runs):
    """REPORT.md's constrained-scenario section (markdown parts), [] without such runs."""
    rows = torque_runs(runs)
    if not rows:
        return []
    limits = _limits(rows[0][1])
    lines = ["| run | solver | budget | status | tracking rms (mm) | max (mm) | running cost | "
             "max violation (N m) | violation integral (N m s) | cycles violating > 1e-4 | "
             "solve p50 (us) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, m in rows:
        v = m.get("constraints", {}).get("torque", {})
        fraction = v.get("violating_fraction")
        lines.append(" | ".join([
            f"| `{name}`", solver_label(m), _budget(m), m["status"],
            _num(m["tracking_error_mm"]["rms"]), _num(m["tracking_error_mm"]["max"]),
            _num(m["running_cost"]["mean"]), _num(v.get("max_violation"), 3),
            _num(v.get("violation_integral"), 3),
            "—" if fraction is None else f"{100 * fraction:.1f} %",
            _num(m["solve_time_us"]["p50"], 3)]) + " |")
    return ["## Scenario `circle-torque-limited` (control bounds)",
            "The circle with torque limits cut below what the unconstrained solution "
            "commands (configs/README.md, `circle-torque-limited.json`, gives the measured "
            "torques behind the cut); "
            f"limits (N m, [lower, upper] per joint): {limits}. The violation is the "
            "commanded torque's (before the plant's clamp to the motors' ctrlrange) outside "
            "the limits, the largest over the joints each cycle, over the scored window. "
            "ddp and agd without projection ignore the bounds: their rows show what the "
            "cut takes away.",
            "\n".join(lines),
            "![torque of the constrained joint](figures/constraints_torque.png)"]


def constrained_joint(series, limits):
    """The joint whose torque comes closest to (or furthest past) its limit."""
    def closeness(j):
        lower, upper = limits[j]
        worst = 0.0
        for ts in series:
            for u in ts[f"torque_{j}_nm"]:
                worst = max(worst, u / upper if upper > 0 else 0, u / lower if lower < 0 else 0)
        return worst
    return max(range(len(limits)), key=closeness)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="RUN.json")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    runs = {os.path.basename(p).split(".json")[0]: read_result(p, "run") for p in args.runs}
    rows = torque_runs(runs)
    if not rows:
        fail(f"no run labelled {LABEL} among {', '.join(args.runs)}")
    limits = _limits(rows[0][1])
    if limits is None:
        fail(f"{rows[0][0]}: constraints.torque is not enabled")
    paths = {name: os.path.join(os.path.dirname(p), runs[name]["time_series"])
             for p in args.runs for name in [os.path.basename(p).split(".json")[0]]}
    series = [(name, m, read_csv(paths[name])) for name, m in rows]
    joint = constrained_joint([ts for _, _, ts in series], limits)

    fig, ax = plt.subplots(figsize=(10, 4.5))
    for name, m, ts in series:
        style = (dict(lw=4, alpha=0.3, color="black", zorder=1) if is_reference(m)
                 else dict(lw=0.9, color=solver_color(solver_label(m)), zorder=2))
        if m["budget"]["mode"] == "equal_compute":
            style["ls"] = "--"
        ax.plot(ts["t_s"], ts[f"torque_{joint}_nm"], label=f"{solver_label(m)}, {_budget(m)}",
                **style)
    for bound in limits[joint]:
        ax.axhline(bound, color="red", lw=1, ls=":")
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"joint {joint + 1} torque (N m)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    ax.set_title(f"circle-torque-limited: joint {joint + 1}'s torque and its limits (red)")
    save(fig, args.out)


if __name__ == "__main__":
    main()
