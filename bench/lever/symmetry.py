#!/usr/bin/python3
"""The asymmetry μ*(a, b) − μ*(b, a) of several study tables on the mirrored
pairs they all have, so that levers (or rates) are compared on the same pairs.

    /usr/bin/python3 bench/lever/symmetry.py [--min X] [--labels A,B,...] TABLE.csv...

A pair is (a, b) with a > b ≥ --min (default 0.1), both (a, b) and (b, a)
finished in every table (replicas averaged, as scripts/reproduction.py
does). Prints one row per pair (a − b, then each table's asymmetry, larger
μs minus larger μr) and, per table, the mean |asymmetry|, the mean signed
one and in how many pairs the larger-μs side is higher. Standard library
only.
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import reproduction  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tables", nargs="+")
    parser.add_argument("--min", type=float, default=0.1)
    parser.add_argument("--labels", help="one per table, comma-separated")
    args = parser.parse_args()
    labels = args.labels.split(",") if args.labels else args.tables
    if len(labels) != len(args.tables):
        print(f"symmetry.py: --labels: {len(labels)} labels for {len(args.tables)} tables", file=sys.stderr)
        return 2
    grids = []
    for table in args.tables:
        if not os.path.isfile(table):
            print(f"symmetry.py: {table}: no such file", file=sys.stderr)
            return 2
        with open(table, newline="") as f:
            header = next(csv.reader(f), [])
        missing = [key for key in ("mu_s", "mu_r", "status", "mu_star") if key not in header]
        if missing:
            print(f"symmetry.py: {table}: no column '{missing[0]}' (a rollcd sweep study.csv has it)", file=sys.stderr)
            return 2
        try:
            grids.append(reproduction.load(table)[0])
        except (ValueError, KeyError) as error:
            print(f"symmetry.py: {table}: not a study table ({error})", file=sys.stderr)
            return 2

    def mu(grid, s, r):
        return grid.get((round(s, 9), round(r, 9)), {}).get("mu_star", math.nan)

    points = set.intersection(*(set(g) for g in grids))
    pairs = sorted((a, b) for (a, b) in points if a > b >= args.min - 1e-9 and (b, a) in points
                   and all(not math.isnan(mu(g, a, b)) and not math.isnan(mu(g, b, a)) for g in grids))
    print(f"{len(pairs)} mirrored pairs (a > b ≥ {args.min:g}) finished in all {len(grids)} tables")
    print()
    print("| (a, b) | a − b | " + " | ".join(labels) + " |")
    print("|---|---|" + "---|" * len(labels))
    for a, b in pairs:
        print(f"| ({a:g}, {b:g}) | {a - b:.2f} | "
              + " | ".join(f"{mu(g, a, b) - mu(g, b, a):+.3f}" for g in grids) + " |")
    if not pairs:
        return 0
    print()
    print("| table | mean \\|asymmetry\\| | mean signed | larger μs higher |")
    print("|---|---|---|---|")
    for label, g in zip(labels, grids):
        d = [mu(g, a, b) - mu(g, b, a) for a, b in pairs]
        print(f"| {label} | {sum(abs(x) for x in d) / len(d):.3f} | {sum(d) / len(d):+.3f} | "
              f"{sum(x > 0 for x in d)} of {len(d)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
