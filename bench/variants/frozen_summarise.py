#!/usr/bin/python3
"""Reads rollcd_frozen_step's CSV files and prints, for each measure, how far
each variant's step at each tolerance sits from the tightest tolerance's step
of the same variant from the same state, and how far the variants sit from
each other at one tolerance: mean +- standard error over the states.

    /usr/bin/python3 bench/variants/frozen_summarise.py OUT.csv...

States of several files are pooled (each file's states are its own); the
reference is each file's tightest tolerance, and the tolerances and variants
must be the same in every file. Exit status 2 for a missing or malformed
file, one without rows, or files of different tolerances or variants."""
import csv
import math
import statistics
import sys

MEASURES = ["mu_star", "wall_ratio", "anisotropy", "coordination", "sliding_fraction", "rolling_fraction"]


def fail(message):
    print(f"frozen_summarise.py: {message}", file=sys.stderr)
    sys.exit(2)


def read(path):
    try:
        with open(path, newline="") as f:
            numbered = [(n, line) for n, line in enumerate(f, start=1) if not line.startswith("#")]
        rows = list(csv.DictReader(line for _, line in numbered))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    except (csv.Error, UnicodeDecodeError):
        fail(f"{path}: not a CSV file")
    if not rows:
        fail(f"{path}: no rows")
    table = {}
    for (n, _), row in zip(numbered[1:], rows):
        try:
            key = (path, int(row["state"]), row["variant"], float(row["tolerance"]))
            table[key] = {m: float(row[m]) for m in MEASURES + ["sweeps", "converged"]}
        except (KeyError, TypeError, ValueError):
            fail(f"{path}: line {n} is malformed")
    return table


def difference_cells(table, states, key_a, key_b):
    """Each measure's mean +- standard error over the states of the row
    key_b(path, state) minus the row key_a(path, state)."""
    cells = []
    for m in MEASURES:
        d = [table[key_b(p, s)][m] - table[key_a(p, s)][m] for p, s in states]
        error = statistics.stdev(d) / math.sqrt(len(d)) if len(d) > 1 else float("nan")
        cells.append(f"{m} {statistics.fmean(d):+.5f} +- {error:.5f}")
    return "; ".join(cells)


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    table = {}
    layout = None
    for path in sys.argv[1:]:
        part = read(path)
        keys = set(part)
        here = (sorted({k[2] for k in keys}), sorted({k[3] for k in keys}, reverse=True))
        if layout is not None and here != layout:
            fail(f"{path}: other variants or tolerances than {sys.argv[1]}")
        states_here = {(k[0], k[1]) for k in keys}
        if len(keys) != len(states_here) * len(here[0]) * len(here[1]):
            fail(f"{path}: not every state has every variant and tolerance")
        layout = here
        table.update(part)
    states = sorted({(k[0], k[1]) for k in table})
    variants, tolerances = layout
    tight = tolerances[-1]
    print(f"# {len(states)} states; variants {', '.join(variants)}; tolerances "
          f"{', '.join(f'{t:g}' for t in tolerances)} (the last is the reference)")
    for v in variants:
        for t in tolerances:
            rows = [table[(p, s, v, t)] for p, s in states if (p, s, v, t) in table]
            sweeps = sum(r["sweeps"] for r in rows) / len(rows)
            converged = sum(r["converged"] for r in rows)
            print(f"{v:21s} {t:8.1e}: {sweeps:9.1f} sweeps a step, {converged:.0f} of {len(rows)} converged")
    print("# a variant at a tolerance minus the same variant at the reference tolerance, same state")
    # The layout check in the loop above makes every key below present.
    for v in variants:
        for t in tolerances[:-1]:
            cells = difference_cells(table, states, lambda p, s: (p, s, v, tight), lambda p, s: (p, s, v, t))
            print(f"{v:21s} {t:8.1e}: {cells}")
    if len(variants) == 2:
        a, b = variants
        print(f"# {b} minus {a}, same state and tolerance")
        for t in tolerances:
            cells = difference_cells(table, states, lambda p, s: (p, s, a, t), lambda p, s: (p, s, b, t))
            print(f"{t:8.1e}: {cells}")


if __name__ == "__main__":
    main()
