#!/usr/bin/python3
"""Reads the runs of bench/variants/run.sh (folders VARIANT-seedN with their
summary.json and timeseries.csv, in one or more OUT folders) and prints, per
variant: each seed's steady-state values, their mean, the standard deviation
over the seeds against the runs' own batch-means errors, and the standard
deviation of mu* within a run's steady state (the part of the strain that
summary.json averages: shear.steady_fraction of the run's config.ini).
Then, for each pair of variants, the mean paired difference with its
standard error and a permutation test of "the two
spreads over seeds are the same" (Levene's statistic on absolute deviations
from each variant's median; labels permuted within the pooled seeds, a fixed
random seed, so the p-value is reproducible). A folder that is missing or
holds no run, a run without its config.ini, and a variant and seed found
twice under one label are refused with status 2
(tests/test_variants_summary_script.py).

An argument LABEL=OUT files OUT's runs under "LABEL/VARIANT" (say, the
tolerance they ran at), so that runs of one variant under two settings are
two groups. Then, for each two labels that share two variants, it also prints
how the paired difference between the variants changes from one label to
the other, seed by seed (the seeds all four runs have), with its standard
error: the test of "the variants differ by as much under both settings".

    /usr/bin/python3 bench/variants/summarise.py [LABEL=]OUT [[LABEL=]OUT...]
"""
import configparser
import csv
import itertools
import json
import math
import os
import random
import re
import statistics
import sys

QUANTITIES = ["mu_star", "nu", "z", "sliding_fraction", "rolling_fraction", "anisotropy"]


def read_run(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(folder, "timeseries.csv")) as f:
        rows = list(csv.DictReader(f))
    config = configparser.ConfigParser(inline_comment_prefixes=(";",))
    if not config.read(os.path.join(folder, "config.ini")):
        fail(f"summarise.py: {folder}: no config.ini")
    steady_fraction = config.getfloat("shear", "steady_fraction")
    final_strain = float(rows[-1]["strain"])
    steady = [float(r["mu_star"]) for r in rows if float(r["strain"]) >= (1.0 - steady_fraction) * final_strain]
    summary["mu_star_within_sd"] = statistics.stdev(steady) if len(steady) > 1 else float("nan")
    return summary


def levene(groups):
    """Levene's W for a list of samples (absolute deviations from medians)."""
    deviations = [[abs(x - statistics.median(g)) for x in g] for g in groups]
    everything = [d for g in deviations for d in g]
    grand = statistics.fmean(everything)
    n, k = len(everything), len(groups)
    between = sum(len(g) * (statistics.fmean(g) - grand) ** 2 for g in deviations)
    within = sum((d - statistics.fmean(g)) ** 2 for g in deviations for d in g)
    return (n - k) / (k - 1) * between / within if within > 0 else float("inf")


def permutation_p(a, b, rounds=20000):
    observed = levene([a, b])
    pooled = a + b
    rng = random.Random(12345)
    hits = 0
    for _ in range(rounds):
        rng.shuffle(pooled)
        if levene([pooled[: len(a)], pooled[len(a):]]) >= observed:
            hits += 1
    return observed, (hits + 1) / (rounds + 1)


def fail(message):
    print(message, file=sys.stderr)
    sys.exit(2)


def spread_ratio(a, b):
    """sd(b) / sd(a); nan where it is not defined."""
    if len(a) < 2 or statistics.stdev(a) == 0.0:
        return float("nan")
    return statistics.stdev(b) / statistics.stdev(a)


def main(argv):
    if len(argv) < 2:
        fail("usage: summarise.py OUT [OUT...]")
    runs = {}
    labels = {}  # group name -> (label, variant)
    for argument in argv[1:]:
        label, out = "", argument
        if "=" in argument and not os.path.isdir(argument):
            label, out = argument.split("=", 1)
        if not os.path.isdir(out):
            fail(f"summarise.py: {out}: not a folder")
        for name in sorted(os.listdir(out)):
            match = re.fullmatch(r"(.+)-seed(\d+)", name)
            folder = os.path.join(out, name)
            if not match or not os.path.exists(os.path.join(folder, "summary.json")):
                continue
            group = f"{label}/{match.group(1)}" if label else match.group(1)
            seed = int(match.group(2))
            if seed in runs.get(group, {}):
                fail(f"summarise.py: {group} seed {seed} found twice (the second in {out})")
            runs.setdefault(group, {})[seed] = read_run(folder)
            labels[group] = (label, match.group(1))
    if not runs:
        fail("summarise.py: no VARIANT-seedN folder with a summary.json in " + " ".join(argv[1:]))
    for variant, by_seed in runs.items():
        print(f"# {variant}: {len(by_seed)} seeds")
        print("seed  mu*      error   within-run sd  nu      z       sliding rolling anisotropy")
        for seed in sorted(by_seed):
            s = by_seed[seed]
            print(f"{seed:4d}  {s['mu_star']:.4f}  {s['mu_star_error']:.4f}  {s['mu_star_within_sd']:.4f}"
                  f"         {s['nu']:.4f}  {s['z']:.4f}  {s['sliding_fraction']:.4f}  {s['rolling_fraction']:.4f}"
                  f"  {s['anisotropy']:.4f}")
        for q in QUANTITIES:
            values = [by_seed[seed][q] for seed in sorted(by_seed)]
            errors = [by_seed[seed][q + "_error"] for seed in sorted(by_seed)]
            sd = statistics.stdev(values) if len(values) > 1 else float("nan")
            rms_error = math.sqrt(statistics.fmean(e * e for e in errors))
            print(f"  {q}: mean {statistics.fmean(values):.4f} +- {sd / math.sqrt(len(values)):.4f},"
                  f" sd over seeds {sd:.4f}, rms batch-means error {rms_error:.4f}")
        within = [by_seed[seed]["mu_star_within_sd"] for seed in by_seed]
        print(f"  mu* within a run's steady state: mean sd {statistics.fmean(within):.4f}")
    names = list(runs)
    for x in range(len(names)):
        for y in range(x + 1, len(names)):
            a, b = runs[names[x]], runs[names[y]]
            seeds = sorted(set(a) & set(b))
            print(f"# {names[y]} - {names[x]}, {len(seeds)} common seeds")
            for q in QUANTITIES:
                diffs = [b[s][q] - a[s][q] for s in seeds]
                se = statistics.stdev(diffs) / math.sqrt(len(diffs)) if len(diffs) > 1 else float("nan")
                va, vb = [a[s][q] for s in seeds], [b[s][q] for s in seeds]
                w, p = permutation_p(va, vb) if len(seeds) > 2 else (float("nan"), float("nan"))
                ratio = spread_ratio(va, vb)
                print(f"  {q}: difference {statistics.fmean(diffs):+.4f} +- {se:.4f};"
                      f" sd ratio {ratio:.2f}, Levene W {w:.2f}, permutation p {p:.4f}")
    print_changes(runs, labels)


def print_changes(runs, labels):
    """For labels L1 < L2 and variants A < B present under both: the change,
    seed by seed, of the paired difference B - A from L1 to L2."""
    names = sorted({label for label, _ in labels.values() if label})
    variants = sorted({variant for _, variant in labels.values()})
    for (l1, l2), (va, vb) in itertools.product(itertools.combinations(names, 2), itertools.combinations(variants, 2)):
        a1, b1, a2, b2 = f"{l1}/{va}", f"{l1}/{vb}", f"{l2}/{va}", f"{l2}/{vb}"
        if not all(g in runs for g in (a1, b1, a2, b2)):
            continue
        seeds = sorted(set(runs[a1]) & set(runs[b1]) & set(runs[a2]) & set(runs[b2]))
        print(f"# ({b2} - {a2}) - ({b1} - {a1}), {len(seeds)} common seeds")
        for q in QUANTITIES if seeds else []:
            changes = [(runs[b2][s][q] - runs[a2][s][q]) - (runs[b1][s][q] - runs[a1][s][q]) for s in seeds]
            se = statistics.stdev(changes) / math.sqrt(len(changes)) if len(changes) > 1 else float("nan")
            print(f"  {q}: change {statistics.fmean(changes):+.4f} +- {se:.4f}")

if __name__ == "__main__":
    main(sys.argv)
