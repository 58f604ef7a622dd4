#!/usr/bin/python3
"""What a study's finished cases cost, and what a time target asks for.

    /usr/bin/python3 bench/study_cost.py results/estrada2008-reduced [--cores 2] [--hours 1]

Reads every cases/*/summary.json: wall time, steps and mean sweeps per step
of each finished case. Prints the means, the wall time per sweep (every
cost of a step included: detection, sweeps, analysis, output), the whole
grid's projected time on the given cores (one case per core, as the study
runs) and how many times less work or time the target needs.
"""
import argparse
import glob
import json
import os
import statistics
import sys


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
    for f in files:
        with open(f) as fh:
            s = json.load(fh)
        wall.append(s["wall_time_s"])
        steps.append(s["steps"])
        sweeps.append(s["sweeps_mean"])
        per_sweep.append(s["wall_time_s"] / (s["steps"] * s["sweeps_mean"]))
    mean_wall = statistics.mean(wall)
    grid_hours = args.grid * mean_wall / args.cores / 3600.0
    print(f"finished cases: {len(files)}")
    print(f"wall time a case: mean {mean_wall:.0f} s, {min(wall):.0f}-{max(wall):.0f} s")
    print(f"steps a case: mean {statistics.mean(steps):.0f}")
    print(f"sweeps a step: mean {statistics.mean(sweeps):.1f}, {min(sweeps):.1f}-{max(sweeps):.1f}")
    print(f"wall time a sweep, all costs of a step included: mean {statistics.mean(per_sweep):.3g} s")
    print(f"grid of {args.grid} cases on {args.cores} cores: {grid_hours:.1f} h; "
          f"{args.hours:g} h needs {grid_hours / args.hours:.1f} times less")
    return 0


if __name__ == "__main__":
    sys.exit(main())
