#!/usr/bin/env python3
"""The table of bench/xi0/run.sh's runs: per run the inertial number, mu*,
xi0 (summary.json), and the signed anisotropy a'(xi) and friction share
mu*(xi) of the two weakest force-level bands (figures/force_levels.dat:
bands 0.25 wide, a' averaged over the steady snapshots)."""
import glob
import json
import os
import sys


def levels(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                rows.append([float(x) for x in line.split()])
    return rows


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: table.py OUT")
    print("| I | seed | mu* | xi0 | a' at xi < 0.25 | a' at 0.25-0.5 | mu*(xi < 0.5) |")
    print("|---|---|---|---|---|---|---|")
    runs = []
    for summary in glob.glob(os.path.join(sys.argv[1], "I*_seed*", "summary.json")):
        folder = os.path.dirname(summary)
        s = json.load(open(summary))
        name = os.path.basename(folder)  # I<nominal>_seed<seed>
        nominal = float(name[1:].split("_seed")[0])
        seed = int(name.rsplit("seed", 1)[1])
        bands = levels(os.path.join(folder, "figures", "force_levels.dat"))
        weak = [b for b in bands if b[0] < 0.5]
        runs.append((-nominal, seed, s, bands, sum(b[2] for b in weak)))
    for _, seed, s, bands, weak_mu in sorted(runs, key=lambda r: (r[0], r[1])):
        print(f"| {s['inertial_number']:.1e} | {seed} | {s['mu_star']:.3f} ± {s['mu_star_error']:.3f} | "
              f"{s['xi0']:.2f} | {bands[0][1]:+.3f} | {bands[1][1]:+.3f} | {weak_mu:+.4f} |")


if __name__ == "__main__":
    main()
