#!/usr/bin/python3
"""Suboptimality (J_k - J*) / |J*| against iterations and wall time, per solver.

Usage: convergence.py SOLVE_JSON [SOLVE_JSON ...] --out OUT_STEM
Each SOLVE_JSON is the output of `mpcbench solve`; J* is the reference's
final cost (the solver whose roles say "reference", Ipopt; the lowest final
cost of any solver when it is absent). One row of
panels per file, so several horizons compare at a glance. Gaps at or below
1e-16 (round-off, or a cost a hair under J*) are drawn at 1e-16.
"""
import argparse

from common import fail, plt, read_result, save, solver_colors, study_reference, study_solvers

FLOOR = 1e-16


def optimum(study, path):
    """(J*, where it comes from)."""
    reference = study_reference(study)
    if reference is not None and study["solvers"][reference]["final_cost"] is not None:
        return study["solvers"][reference]["final_cost"], reference
    costs = {name: s["final_cost"] for name, s in study["solvers"].items()
             if s["final_cost"] is not None}
    if not costs:
        fail(f"{path}: no solver results")
    best = min(costs, key=costs.get)
    return costs[best], f"lowest: {best}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("inputs", nargs="+")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()

    fig, axes = plt.subplots(len(args.inputs), 2, figsize=(11, 4 * len(args.inputs)), squeeze=False)
    for row, path in zip(axes, args.inputs):
        study = read_result(path, "solve")
        colors = solver_colors(study["solvers"])
        j_star, source = optimum(study, path)
        horizon = study.get("config", {}).get("ocp", {}).get("horizon", "?")
        dt = study.get("config", {}).get("ocp", {}).get("dt_s", "?")
        for name in study_solvers(study):
            iterations = study["solvers"][name]["iterations"]
            gap = [max((it["cost"] - j_star) / abs(j_star), FLOOR) for it in iterations]
            k = list(range(1, len(gap) + 1))
            t_ms = [it["elapsed_us"] * 1e-3 for it in iterations]
            row[0].loglog(k, gap, label=name, color=colors[name])
            row[1].loglog(t_ms, gap, label=name, color=colors[name])
        row[0].set_xlabel("iteration")
        row[1].set_xlabel("wall time (ms)")
        for ax in row:
            ax.set_ylabel("suboptimality (J - J*) / |J*|")
            ax.set_title(f"N = {horizon}, dt = {dt} s; J* = {j_star:.6g} ({source})", fontsize=10)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(loc="center right", fontsize=8)
    fig.suptitle(f"Convergence from u = g(q0): one open-loop solve per solver "
                 f"(gaps <= {FLOOR:g} drawn at {FLOOR:g})", fontsize=11)
    save(fig, args.out)


if __name__ == "__main__":
    main()
