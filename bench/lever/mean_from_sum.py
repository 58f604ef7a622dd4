#!/usr/bin/python3
"""A study table for the mean lever, read off one for the article's sum lever.

    /usr/bin/python3 bench/lever/mean_from_sum.py STUDY.csv [--max-mu-r X] > MEAN.csv
    /usr/bin/python3 scripts/reproduction.py MEAN.csv

With material.rolling_lever = mean, the disk-disk rolling bound is
μr (R_i + R_j)/2 f_n, which is the sum lever's bound μr' (R_i + R_j) f_n at
μr' = μr/2; the wall lever is R under either choice, and the analysis
classifies rolling contacts with the run's own bound. So a run at
(μs, μr) with the mean lever solves the same problems as a run at
(μs, μr/2) with the sum lever; only the solver's path
differs: the torque scale of its change and residual norms,
which decide its stop and its momentum restarts, so the iterates part
(docs/MODEL.md, "The rolling lever"; the runs that check it:
bench/lever/README.md). This writes STUDY.csv's rows with mu_r doubled (and
the case renamed NAME_as_mean), up to --max-mu-r of the new μr (default: the
table's largest μr, so that the result covers the original range), so that
scripts/reproduction.py and scripts/compare_studies.py read the mean
lever's map; its solver statistics (sweeps, steps at the sweep limit, wall
time) stay the sum lever's runs'. Standard library only.
"""
import argparse
import csv
import glob
import os
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("table")
    parser.add_argument("--max-mu-r", type=float, default=None)
    args = parser.parse_args()
    try:
        with open(args.table, newline="") as f:
            reader = csv.DictReader(f)
            fields = reader.fieldnames or []
            rows = list(reader)
    except OSError as error:
        print(f"mean_from_sum.py: {args.table}: {error.strerror}", file=sys.stderr)
        return 2
    for needed in ("case", "mu_s", "mu_r"):
        if needed not in fields:
            print(f"mean_from_sum.py: {args.table}: no column '{needed}' (a rollcd sweep study.csv has it)",
                  file=sys.stderr)
            return 2
    if "material.rolling_lever" in fields or "rolling_lever" in fields:
        print(f"mean_from_sum.py: {args.table}: has a lever column; it must be a sum-lever table", file=sys.stderr)
        return 2
    if args.max_mu_r is not None and not args.max_mu_r >= 0:
        print(f"mean_from_sum.py: --max-mu-r {args.max_mu_r}: must be a number >= 0", file=sys.stderr)
        return 2
    converted = [row["case"] for row in rows if row["case"].endswith("_as_mean")]
    if converted:
        print(f"mean_from_sum.py: {args.table}: case {converted[0]} is already the mean lever's (this script's output)",
              file=sys.stderr)
        return 2
    # A rollcd sweep table does not name the lever; its cases' case.ini do.
    cases = os.path.join(os.path.dirname(os.path.abspath(args.table)), "cases")
    for ini in sorted(glob.glob(os.path.join(cases, "*", "case.ini"))):
        try:
            with open(ini) as f:
                levers = [line.split("=", 1)[1].strip() for line in f if line.startswith("rolling_lever")]
        except OSError as error:
            print(f"mean_from_sum.py: {ini}: {error.strerror}", file=sys.stderr)
            return 2
        if levers and levers[0] != "sum":
            print(f"mean_from_sum.py: {ini}: rolling_lever = {levers[0]}; the table must be a sum-lever study's",
                  file=sys.stderr)
            return 2
    try:
        largest = max(float(row["mu_r"]) for row in rows) if rows else 0.0
    except ValueError:
        print(f"mean_from_sum.py: {args.table}: a mu_r that is not a number", file=sys.stderr)
        return 2
    limit = largest if args.max_mu_r is None else args.max_mu_r
    out = csv.DictWriter(sys.stdout, fieldnames=fields, lineterminator="\n")
    out.writeheader()
    for row in rows:
        doubled = round(2 * float(row["mu_r"]), 9)
        if doubled > limit + 1e-9:
            continue
        row = dict(row, mu_r=f"{doubled:g}", case=row["case"] + "_as_mean")
        out.writerow(row)
    return 0


if __name__ == "__main__":
    sys.exit(main())
