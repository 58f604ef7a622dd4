#!/usr/bin/env python3
"""The table of bench/readings/seeds.sh's runs for two of its settings:
each reading's mean over the seeds both have, the mean of the paired
differences (OTHER - BASE, seed by seed) with its standard error, and the
spread (standard deviation) across seeds under BASE.

    /usr/bin/python3 bench/readings/compare.py OUT_DIR BASE_LABEL OTHER_LABEL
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
    if len(sys.argv) != 4:
        sys.exit("usage: compare.py OUT_DIR BASE_LABEL OTHER_LABEL")
    out, base, other = sys.argv[1:]
    runs = {}
    for path in glob.glob(os.path.join(out, "s*-*", "summary.json")):
        seed, label = os.path.basename(os.path.dirname(path))[1:].split("-", 1)
        with open(path) as f:
            runs[(int(seed), label)] = json.load(f)
    seeds = sorted({s for s, label in runs if (s, base) in runs and (s, other) in runs})
    if not seeds:
        sys.exit(f"compare.py: no seed in {out} has both {base} and {other}")
    print(f"{len(seeds)} seeds with both {base} and {other}: {seeds}")
    print(f"| reading | {base}: mean | {other}: mean | {other} - {base} | spread across seeds ({base}) |")
    print("|---|---|---|---|---|")
    for key in KEYS:
        a = [runs[(s, base)][key] for s in seeds]
        b = [runs[(s, other)][key] for s in seeds]
        d = [y - x for x, y in zip(a, b)]
        err = sd(d) / math.sqrt(len(d)) if len(d) > 1 else float("nan")
        print(f"| {key} | {mean(a):.4g} | {mean(b):.4g} | {mean(d):+.3g} ± {err:.2g} | {sd(a):.3g} |")


if __name__ == "__main__":
    main()
