#!/usr/bin/python3
"""What the whole reduced study would cost today, from a sample of its cases.

    /usr/bin/python3 bench/study_sample/estimate.py SAMPLE_DIR [--study-dir results/estrada2008-reduced]
        [--cores 2]

SAMPLE_DIR is a `rollcd sweep` folder whose cases are some of the finished
study's (the same case names: bench/study_sample/coarse.ini's 20). Prints,
case by case, the study's wall time, sweeps of the run and mu* beside the
sample's, then two estimates of the whole grid on the given cores, one case
per core as the pool runs them:

- by the mean: every case of the grid at the sample's mean wall time (the
  sample being a regular sub-grid of the map);
- by the sweeps: every case of the grid at the study's own sweeps of that
  case (steps times sweeps a step, which no load changes) times the sample's
  wall time per study sweep (sum of the sample's wall times over the sum of
  the same cases' study sweeps), so that where the map is dearer or cheaper
  than the sample's points it counts.

Wall times are wall_time_s, settling included, as the study's own cost
(bench/study_cost.py) counts them.
"""
import argparse
import glob
import json
import math
import os
import statistics
import sys


def cases(folder):
    """{case name: summary} of a sweep folder's finished cases."""
    found = {}
    for path in sorted(glob.glob(os.path.join(folder, "cases", "*", "summary.json"))):
        with open(path) as fh:
            found[os.path.basename(os.path.dirname(path))] = json.load(fh)
    return found


def run_sweeps(summary):
    return summary["steps"] * summary["sweeps_mean"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sample")
    parser.add_argument("--study-dir", default="results/estrada2008-reduced")
    parser.add_argument("--cores", type=int, default=2)
    args = parser.parse_args()
    sample, study = cases(args.sample), cases(args.study_dir)
    if not sample:
        print(f"estimate.py: no cases/*/summary.json under {args.sample}", file=sys.stderr)
        return 2
    missing = sorted(set(sample) - set(study))
    if missing:
        print(f"estimate.py: {args.sample}: case {missing[0]} is not in {args.study_dir}", file=sys.stderr)
        return 2

    print(f"{'case':<20} {'wall s':>15} {'sweeps, millions':>17} {'sweeps a step':>14} "
          f"{'mu*':>27} {'d mu*/error':>11}")
    print(f"{'':<20} {'study  sample':>15} {'study  sample':>17} {'study sample':>14} "
          f"{'study          sample':>27}")
    differences = []
    for name, new in sample.items():
        old = study[name]
        error = math.hypot(old["mu_star_error"], new["mu_star_error"])
        difference = new["mu_star"] - old["mu_star"]
        differences.append(difference / error if error > 0 else float("nan"))
        print(f"{name:<20} {old['wall_time_s']:7.0f} {new['wall_time_s']:7.0f} "
              f"{run_sweeps(old) / 1e6:8.2f} {run_sweeps(new) / 1e6:8.2f} "
              f"{old['sweeps_mean']:6.1f} {new['sweeps_mean']:6.1f} "
              f"{old['mu_star']:.3f} ± {old['mu_star_error']:.3f}  {new['mu_star']:.3f} ± {new['mu_star_error']:.3f} "
              f"{differences[-1]:+11.1f}")

    names = list(sample)
    sample_wall = sum(sample[n]["wall_time_s"] for n in names)
    study_wall = sum(study[n]["wall_time_s"] for n in names)
    print(f"\nsample: {len(names)} cases, wall time {sample_wall:.0f} s against {study_wall:.0f} s in the study "
          f"({study_wall / sample_wall:.2f} times less); sweeps of the runs "
          f"{sum(run_sweeps(sample[n]) for n in names) / 1e6:.1f} against "
          f"{sum(run_sweeps(study[n]) for n in names) / 1e6:.1f} million")
    print("wall time, settling included, over the shear's sweeps: sample "
          f"{statistics.mean(sample[n]['wall_time_s'] / run_sweeps(sample[n]) for n in names) * 1e6:.1f} us, "
          "the same cases in the study "
          f"{statistics.mean(study[n]['wall_time_s'] / run_sweeps(study[n]) for n in names) * 1e6:.1f} us "
          "(means over the cases)")
    settle = [sample[n]["settle_wall_time_s"] for n in names if "settle_wall_time_s" in sample[n]]
    if len(settle) == len(names):
        print(f"settling: {sum(settle) / sample_wall * 100:.0f} % of the sample's wall time")
    print(f"mu*, sample minus study, in combined errors: mean {statistics.mean(differences):+.2f}, "
          f"largest {max(differences, key=abs):+.1f}")

    grid = len(study)
    by_mean = grid * statistics.mean(sample[n]["wall_time_s"] for n in names) / args.cores
    per_study_sweep = sample_wall / sum(run_sweeps(study[n]) for n in names)
    by_sweeps = sum(run_sweeps(s) for s in study.values()) * per_study_sweep / args.cores
    study_hours = sum(s["wall_time_s"] for s in study.values()) / args.cores / 3600
    print(f"\nthe whole grid, {grid} cases on {args.cores} cores: by the mean {by_mean / 3600:.1f} h, "
          f"by the sweeps {by_sweeps / 3600:.1f} h (the study as run: {study_hours:.1f} h)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
