#!/usr/bin/env python3
"""The table of bench/stopping/seeds.sh's runs: each reading's mean over
the seeds under each stop rule, the mean of the paired differences
(residual - change, seed by seed) with its standard error, and the spread
(standard deviation) across seeds under the change rule.

    /usr/bin/python3 bench/stopping/compare.py OUT_DIR
"""
import glob
import json
import math
import os
import sys

KEYS = ["mu_star", "mu_star_wall", "nu", "nu_star", "z", "sliding_fraction", "rolling_fraction", "anisotropy",
        "xi0", "max_overlap", "sweeps_mean", "shear_wall_time_s"]


def mean(xs):
    return sum(xs) / len(xs)


def sd(xs):
    m = mean(xs)
    return math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else float("nan")


def main():
    out = sys.argv[1]
    runs = {}
    for path in glob.glob(os.path.join(out, "s*-*", "summary.json")):
        seed, rule = os.path.basename(os.path.dirname(path))[1:].split("-")
        runs[(int(seed), rule)] = json.load(open(path))
    seeds = sorted({s for s, r in runs if (s, "change") in runs and (s, "residual") in runs})
    print(f"{len(seeds)} seeds with both rules: {seeds}")
    print("| reading | change: mean | residual: mean | residual - change | spread across seeds (change) |")
    print("|---|---|---|---|---|")
    for key in KEYS:
        a = [runs[(s, "change")][key] for s in seeds]
        b = [runs[(s, "residual")][key] for s in seeds]
        d = [y - x for x, y in zip(a, b)]
        err = sd(d) / math.sqrt(len(d)) if len(d) > 1 else float("nan")
        print(f"| {key} | {mean(a):.4g} | {mean(b):.4g} | {mean(d):+.3g} ± {err:.2g} | {sd(a):.3g} |")


if __name__ == "__main__":
    main()
