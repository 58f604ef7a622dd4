#!/usr/bin/python3
"""What a study's finished cases cost, and what a time target asks for.

    /usr/bin/python3 bench/study_cost.py results/estrada2008-reduced [--cores 2] [--hours 1]
        [--study examples/study_article.ini]

Reads every cases/*/summary.json: wall time, steps and mean sweeps per step
of each finished case. Prints the means, the wall time per sweep (every
cost of a shear step included: detection, sweeps, analysis, output; from
shear_wall_time_s where the summary has it, else from the whole run's
wall_time_s, the settling included), the whole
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


def ini_values(path, wanted_section):
    """The keys of one section of an INI file, as strings ({} when absent)."""
    values = {}
    if not os.path.isfile(path):
        return values
    section = None
    with open(path) as fh:
        for line in fh:
            line = line.split("#")[0].split(";")[0].strip()
            if line.startswith("[") and line.endswith("]"):
                section = line[1:-1].strip()
            elif section == wanted_section and "=" in line:
                key, value = (part.strip() for part in line.split("=", 1))
                values[key] = value
    return values


def max_sweeps(config_path):
    """solver.max_sweeps from a resolved config.ini, or None."""
    value = ini_values(config_path, "solver").get("max_sweeps")
    return int(value) if value is not None else None


def axis(study, name, path):
    """The values of one grid axis: NAME_list, or NAME_from/_to/_step."""
    if name + "_list" in study:
        return [float(v) for v in study[name + "_list"].replace(",", " ").split()]
    try:
        start, stop, step = (float(study[f"{name}_{k}"]) for k in ("from", "to", "step"))
    except KeyError as missing:
        raise ValueError(f"{path}: [study] has no {name}_list and no {missing.args[0]}")
    if step <= 0:
        return [start]
    count = int(round((stop - start) / step)) + 1
    return [start + i * step for i in range(count)]


def time_left(study_path, cases, cores):
    """(cases in the grid, cases left, their wall time in s on the cores, their sweeps).

    Each case left is given its nearest finished cases' mean wall time and sweeps."""
    study = ini_values(study_path, "study")
    if not study:
        raise ValueError(f"{study_path}: no [study] section")
    mu_s_axis, mu_r_axis = axis(study, "mu_s", study_path), axis(study, "mu_r", study_path)
    replicas = int(study.get("replicas", "1"))

    def index(values, x):
        best = min(range(len(values)), key=lambda i: abs(values[i] - x))
        return best if abs(values[best] - x) < 1e-9 else None

    done = {}
    for mu_s, mu_r, wall, sweeps in cases:
        i, j = index(mu_s_axis, mu_s), index(mu_r_axis, mu_r)
        if i is None or j is None:
            raise ValueError(f"{study_path}: a finished case at mu_s = {mu_s:g}, mu_r = {mu_r:g} is not on its grid")
        done.setdefault((i, j), []).append((wall, sweeps))
    grid, left, seconds, sweeps_left = len(mu_s_axis) * len(mu_r_axis) * replicas, 0, 0.0, 0.0
    for i in range(len(mu_s_axis)):
        for j in range(len(mu_r_axis)):
            missing = replicas - len(done.get((i, j), []))
            if missing <= 0:
                continue
            distance = min(max(abs(i - a), abs(j - b)) for a, b in done)
            near = [c for (a, b), found in done.items() if max(abs(i - a), abs(j - b)) == distance for c in found]
            left += missing
            seconds += missing * statistics.mean(c[0] for c in near)
            sweeps_left += missing * statistics.mean(c[1] for c in near)
    return grid, left, seconds / cores, sweeps_left


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results")
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--hours", type=float, default=1.0)
    parser.add_argument("--grid", type=int, help="cases in the whole grid (default: the study's, else 221)")
    parser.add_argument("--study", help="the study file, for the time left case by case")
    args = parser.parse_args()
    files = sorted(glob.glob(os.path.join(args.results, "cases", "*", "summary.json")))
    if not files:
        print(f"study_cost.py: no cases/*/summary.json under {args.results}", file=sys.stderr)
        return 2
    wall, steps, sweeps, per_sweep = [], [], [], []
    shear_only = 0
    at_limit_steps, at_limit_sweeps, known_limits = 0, 0, True
    located = []  # (mu_s, mu_r, wall time, sweeps) of the cases whose summary or config.ini places them
    for f in files:
        with open(f) as fh:
            s = json.load(fh)
        wall.append(s["wall_time_s"])
        steps.append(s["steps"])
        sweeps.append(s["sweeps_mean"])
        # steps and sweeps_mean are the shear's: where the summary splits the
        # wall time (since 9c5ae95), a sweep's cost leaves the settling out.
        shear_wall = s.get("shear_wall_time_s")
        if shear_wall is not None:
            shear_only += 1
        per_sweep.append((s["wall_time_s"] if shear_wall is None else shear_wall) / (s["steps"] * s["sweeps_mean"]))
        config = os.path.join(os.path.dirname(f), "config.ini")
        # Older summaries lack the coefficients; their config.ini has them.
        place = s if "mu_s" in s and "mu_r" in s else ini_values(config, "material")
        if "mu_s" in place and "mu_r" in place:
            located.append((float(place["mu_s"]), float(place["mu_r"]), s["wall_time_s"],
                            s["steps"] * s["sweeps_mean"]))
        limit = max_sweeps(config)
        if limit is None or "nonconverged_steps" not in s:
            known_limits = False
        else:
            at_limit_steps += s["nonconverged_steps"]
            at_limit_sweeps += s["nonconverged_steps"] * limit
    left = None
    if args.study:
        if len(located) != len(files):
            print(f"study_cost.py: {len(files) - len(located)} finished cases have no mu_s and mu_r "
                  f"in their summary.json or config.ini, so the time left cannot be placed on the grid",
                  file=sys.stderr)
            return 2
        try:
            grid, left, seconds, sweeps_left = time_left(args.study, located, args.cores)
        except (OSError, ValueError) as error:
            print(f"study_cost.py: {error}", file=sys.stderr)
            return 2
        if args.grid is None:
            args.grid = grid
    if args.grid is None:
        args.grid = 221
    mean_wall = statistics.mean(wall)
    grid_hours = args.grid * mean_wall / args.cores / 3600.0
    print(f"finished cases: {len(files)}")
    print(f"wall time a case: mean {mean_wall:.0f} s, {min(wall):.0f}-{max(wall):.0f} s; "
          f"all of them {sum(wall) / args.cores / 3600.0:.1f} h on {args.cores} cores")
    print(f"steps a case: mean {statistics.mean(steps):.0f}")
    print(f"sweeps a step: mean {statistics.mean(sweeps):.1f}, {min(sweeps):.1f}-{max(sweeps):.1f}")
    split = ("" if shear_only == 0 else
             f" (the shear's own wall time in {shear_only} of {len(files)} cases, the whole run's in the others)")
    print(f"wall time a sweep, all costs of a step included: mean {statistics.mean(per_sweep):.3g} s{split}")
    if known_limits:
        total_sweeps = sum(n * m for n, m in zip(steps, sweeps))
        print(f"steps at the sweep limit: {100.0 * at_limit_steps / sum(steps):.1f} % of the steps, "
              f"at least {100.0 * at_limit_sweeps / total_sweeps:.1f} % of the sweeps")
    print(f"grid of {args.grid} cases on {args.cores} cores: {grid_hours:.1f} h; "
          f"{args.hours:g} h needs {grid_hours / args.hours:.1f} times less")
    if located:
        # Sweeps a case are the machine's share taken out: cases run in
        # different sessions ran on a VM whose speed changes from day to day.
        print("by mu_s (wall time and sweeps a case, wall time a sweep):")
        for mu_s in sorted({c[0] for c in located}):
            walls = [c[2] for c in located if c[0] == mu_s]
            work = [c[3] for c in located if c[0] == mu_s]
            print(f"  mu_s = {mu_s:g}: {len(walls)} case{'' if len(walls) == 1 else 's'}, mean {statistics.mean(walls):.0f} s, "
                  f"{statistics.mean(work) / 1e6:.2f} million sweeps, {1e6 * sum(walls) / sum(work):.0f} us")
    if left is not None:
        rate = sum(c[2] for c in located) / sum(c[3] for c in located)
        print(f"left: {left} cases, {seconds / 3600.0:.1f} h on {args.cores} cores "
              f"(each case at the mean wall time of its nearest finished cases on the grid); "
              f"{sweeps_left / 1e6:.0f} million sweeps, {sweeps_left * rate / args.cores / 3600.0:.1f} h "
              f"at {1e6 * rate:.0f} us a sweep (all finished cases)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
