#!/usr/bin/python3
"""Two runs of scripts/validate-quick.sh side by side, pair by pair: the
variant of the first folder against that of the second (for instance the
default against `--set solver.variant=accelerated`), from each pair's
summary.json. Prints one Markdown row a (mu_s, mu_r) pair: both mu* with
their batch-means errors, their difference over the combined error, sweeps
a step, steps at the sweep limit, the largest overlap and the shear's wall
time (the second folder's over the first's, so > 1 means the first is
faster).

    /usr/bin/python3 bench/variants/validate_pairs.py FIRST_OUT SECOND_OUT

Both folders must hold the same pairs; a folder without runs, or a pair in
one folder only, is refused with status 2. Standard library only.
"""
import glob
import json
import os
import sys


def runs(folder):
    found = {}
    for path in sorted(glob.glob(os.path.join(folder, "*", "summary.json"))):
        found[os.path.basename(os.path.dirname(path))] = json.load(open(path))
    return found


def main(argv):
    if len(argv) != 3:
        print("usage: validate_pairs.py FIRST_OUT SECOND_OUT", file=sys.stderr)
        return 2
    first, second = runs(argv[1]), runs(argv[2])
    for folder, found in ((argv[1], first), (argv[2], second)):
        if not found:
            print(f"validate_pairs.py: {folder}: no runs (*/summary.json)", file=sys.stderr)
            return 2
    if set(first) != set(second):
        only = sorted(set(first) ^ set(second))
        print(f"validate_pairs.py: pairs in one folder only: {', '.join(only)}", file=sys.stderr)
        return 2
    print("| (mu_s, mu_r) | mu*, first | mu*, second | difference / combined error | sweeps a step, first / second "
          "| steps at the limit, first / second | largest overlap/<d>, first / second "
          "| shear wall time, second / first |")
    print("|---|---|---|---|---|---|---|---|")
    for name in sorted(first):
        a, b = first[name], second[name]
        difference = a["mu_star"] - b["mu_star"]
        error = (a["mu_star_error"] ** 2 + b["mu_star_error"] ** 2) ** 0.5
        print(f"| ({a['mu_s']:g}, {a['mu_r']:g}) | {a['mu_star']:.3f} ± {a['mu_star_error']:.3f} "
              f"| {b['mu_star']:.3f} ± {b['mu_star_error']:.3f} | {difference:+.3f} / {error:.3f} ({difference / error:+.1f}) "
              f"| {a['sweeps_mean']:.1f} / {b['sweeps_mean']:.1f} | {a['nonconverged_steps']} / {b['nonconverged_steps']} "
              f"| {a['max_overlap']:.2g} / {b['max_overlap']:.2g} "
              f"| {b['shear_wall_time_s']:.1f} / {a['shear_wall_time_s']:.1f} s = "
              f"{b['shear_wall_time_s'] / a['shear_wall_time_s']:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
