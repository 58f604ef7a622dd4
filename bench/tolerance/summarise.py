#!/usr/bin/python3
"""The table of bench/tolerance/run.sh's and run-study.sh's runs, as Markdown.

    /usr/bin/python3 bench/tolerance/summarise.py OUT

One row per run, then per pair and tolerance the mean of mu* over the seeds
with the standard error of that mean from the spread between seeds, and the
paired difference (tight minus loose tolerance, same seed). A folder of
time-step pairs (run-study.sh with DT, folders named _dtDT_) gives the same
tables by time step, the difference being the larger step's mu* minus the
smaller's. One folder holds one kind of pair."""
import json
import math
import re
import sys
from pathlib import Path

NAME = re.compile(r"mus(?P<mu_s>[^_]+)_mur(?P<mu_r>[^_]+)_(?P<kind>tol|dt)(?P<setting>[^_]+)_seed(?P<seed>\d+)$")
# Per kind of pair: the column's name, whether the setting under test is the
# larger value, and how the difference is named.
# The steady-state quantities set side by side for each pair.
QUANTITIES = ["mu_star", "mu_star_wall", "mu_ns_nr", "nu", "nu_star", "z", "anisotropy", "k"]
KINDS = {"tol": ("tolerance", False, "μ*(tight) − μ*(loose)"), "dt": ("Δt", True, "μ*(larger Δt) − μ*(smaller Δt)")}


def mean_and_error(values):
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, float("nan")
    var = sum((v - mean) ** 2 for v in values) / (n - 1)
    return mean, math.sqrt(var / n)


def main(argv):
    if len(argv) != 2:
        print("usage: summarise.py OUT", file=sys.stderr)
        return 2
    runs = []
    if not Path(argv[1]).is_dir():
        print(f"summarise.py: {argv[1]} is not a folder", file=sys.stderr)
        return 2
    for folder in sorted(Path(argv[1]).iterdir()):
        match = NAME.match(folder.name)
        summary = folder / "summary.json"
        if not match or not summary.is_file():
            continue
        s = json.loads(summary.read_text())
        runs.append({**match.groupdict(), **s})
    if not runs:
        print(f"summarise.py: no finished runs in {argv[1]}", file=sys.stderr)
        return 2
    kinds = {r["kind"] for r in runs}
    if len(kinds) > 1:
        print(f"summarise.py: {argv[1]} mixes tolerance and time-step pairs", file=sys.stderr)
        return 2
    column, tested_is_larger, difference_name = KINDS[kinds.pop()]
    print(f"| μs | μr | {column} | seed | μ* | steps at the limit | sweeps per step | largest overlap/⟨d⟩ | wall time |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in runs:
        print(f"| {r['mu_s']} | {r['mu_r']} | {r['setting']} | {r['seed']} | {r['mu_star']:.3f} ± {r['mu_star_error']:.3f} "
              f"| {r['nonconverged_steps']}/{r['steps']} | {r['sweeps_mean']:.1f} | {r['max_overlap']:.1e} "
              f"| {r['wall_time_s']:.0f} s |")
    print()
    print(f"| μs | μr | {column} | seeds | mean μ* ± error between seeds |")
    print("|---|---|---|---|---|")
    groups = {}
    for r in runs:
        groups.setdefault((r["mu_s"], r["mu_r"], r["setting"]), []).append(r)
    for (mu_s, mu_r, setting), group in groups.items():
        mean, error = mean_and_error([r["mu_star"] for r in group])
        print(f"| {mu_s} | {mu_r} | {setting} | {len(group)} | {mean:.3f} ± {error:.3f} |")
    pairs = {}
    for r in runs:
        pairs.setdefault((r["mu_s"], r["mu_r"], r["seed"]), {})[r["setting"]] = r
    differences = {}
    structure = []
    for (mu_s, mu_r, seed), by_setting in pairs.items():
        if len(by_setting) == 2:
            reference, tested = sorted(by_setting, key=float, reverse=not tested_is_larger)
            differences.setdefault((mu_s, mu_r, tested, reference), []).append(
                by_setting[tested]["mu_star"] - by_setting[reference]["mu_star"])
            structure.append((mu_s, mu_r, seed, by_setting[reference], by_setting[tested]))
    if differences:
        print()
        print(f"| μs | μr | {difference_name}, same seed | seeds | mean ± error |")
        print("|---|---|---|---|---|")
        for (mu_s, mu_r, tested, reference), d in differences.items():
            mean, error = mean_and_error(d)
            listed = ", ".join(f"{x:+.3f}" for x in d)
            print(f"| {mu_s} | {mu_r} | {tested} − {reference}: {listed} | {len(d)} | {mean:+.3f} ± {error:.3f} |")
        # Each pair's steady state beside each other, the difference in units
        # of the two batch-means errors combined (which understate the spread
        # between samples, so the ratio overstates the significance).
        print()
        print(f"| μs | μr | seed | quantity | reference ({column}) | under test ({column}) | difference "
              "| / combined error |")
        print("|---|---|---|---|---|---|---|---|")
        for mu_s, mu_r, seed, reference, tested in structure:
            for key in QUANTITIES:
                # Undefined values (k of a frictionless sample: null) are left out.
                if reference.get(key) is None or tested.get(key) is None:
                    continue
                a, b = reference[key], tested[key]
                ea, eb = reference.get(key + "_error") or 0.0, tested.get(key + "_error") or 0.0
                combined = math.hypot(ea, eb)
                ratio = f"{(b - a) / combined:+.1f}" if combined > 0 else "-"
                print(f"| {mu_s} | {mu_r} | {seed} | {key} | {a:.4f} ± {ea:.4f} ({reference['setting']}) "
                      f"| {b:.4f} ± {eb:.4f} ({tested['setting']}) | {b - a:+.4f} | {ratio} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
