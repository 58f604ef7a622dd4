#!/usr/bin/python3
"""What a study's finished cases cost, and what a time target asks for.

    /usr/bin/python3 bench/study_cost.py results/estrada2008-reduced [--cores 2] [--hours 1]

Reads every cases/*/summary.json: wall time, steps and mean sweeps per step
of each finished case. Prints the means, the wall time per sweep (every
cost of a step included: detection, sweeps, analysis, output), the whole
grid's projected time on the given cores (one case per core, as the study
runs) and how many times less work or time the target needs. Where every
case also has its config.ini, it prints the share of the steps that ended
at the sweep limit and the share of the sweeps they took at least (a step
at the limit did solver.max_sweeps sweeps or more, with closing rounds), so
that one can see whether the limit is where the sweeps go.
"""
import argparse
import glob
import json
import os
import statistics
import sys


def max_sweeps(config_path):
    """solver.max_sweeps from a resolved config.ini, or None."""
    if not os.path.isfile(config_path):
        return None
    section = None
    with open(config_path) as fh:
        for line in fh:
            line = line.split("#")[0].split(";")[0].strip()
            if line.startswith("[") and line.endswith("]"):
                section = line[1:-1].strip()
            elif section == "solver" and "=" in line:
                key, value = (part.strip() for part in line.split("=", 1))
                if key == "max_sweeps":
                    return int(value)
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results")
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--hours", type=float, default=1.0)
    parser.add_argument("--grid", type=int, default=221, help="cases in the whole grid")
    args = parser.parse_args()
    files = sorted(glob.glob(os.path.join(args.results, "cases", "*", "summary.json")))
    if not files:
        print(f"study_cost.py: no cases/*/summary.json under {args.results}", file=sys.stderr)
        return 2
    wall, steps, sweeps, per_sweep = [], [], [], []
    at_limit_steps, at_limit_sweeps, known_limits = 0, 0, True
    for f in files:
        with open(f) as fh:
            s = json.load(fh)
        wall.append(s["wall_time_s"])
        steps.append(s["steps"])
        sweeps.append(s["sweeps_mean"])
        per_sweep.append(s["wall_time_s"] / (s["steps"] * s["sweeps_mean"]))
        limit = max_sweeps(os.path.join(os.path.dirname(f), "config.ini"))
        if limit is None or "nonconverged_steps" not in s:
            known_limits = False
        else:
            at_limit_steps += s["nonconverged_steps"]
            at_limit_sweeps += s["nonconverged_steps"] * limit
    mean_wall = statistics.mean(wall)
    grid_hours = args.grid * mean_wall / args.cores / 3600.0
    print(f"finished cases: {len(files)}")
    print(f"wall time a case: mean {mean_wall:.0f} s, {min(wall):.0f}-{max(wall):.0f} s")
    print(f"steps a case: mean {statistics.mean(steps):.0f}")
    print(f"sweeps a step: mean {statistics.mean(sweeps):.1f}, {min(sweeps):.1f}-{max(sweeps):.1f}")
    print(f"wall time a sweep, all costs of a step included: mean {statistics.mean(per_sweep):.3g} s")
    if known_limits:
        total_sweeps = sum(n * m for n, m in zip(steps, sweeps))
        print(f"steps at the sweep limit: {100.0 * at_limit_steps / sum(steps):.1f} % of the steps, "
              f"at least {100.0 * at_limit_sweeps / total_sweeps:.1f} % of the sweeps")
    print(f"grid of {args.grid} cases on {args.cores} cores: {grid_hours:.1f} h; "
          f"{args.hours:g} h needs {grid_hours / args.hours:.1f} times less")
    return 0


if __name__ == "__main__":
    sys.exit(main())
