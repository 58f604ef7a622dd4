#!/usr/bin/python3
"""Cachegrind's counts per NLGS contact update, for the solver's functions.

    per_update.py CACHEGRIND_OUT BENCH_CSV [FUNCTION ...]

CACHEGRIND_OUT is a `valgrind --tool=cachegrind --cache-sim=yes
--branch-sim=yes` output of one rollcd_bench run, BENCH_CSV that run's CSV
(one scene). The updates are the CSV's contacts x sweeps per step x steps,
summed over its workloads (the contact count is the one at a workload's last
step, so this is close, not exact). FUNCTION defaults to the accelerated
variant's sweep (sweep_rows) and the rest of its solve
(rcdContacts_SolveAccelerated: the extrapolation pass, the sort, the
residual checks). Prints one line per function and their sum: instructions,
data reads and writes, first-level and last-level (as simulated: --LL)
misses, conditional branches and their mispredictions, each per update.
"""
import csv
import sys

EVENTS = ["Ir", "Dr", "Dw", "D1mr", "D1mw", "DLmr", "DLmw", "Bc", "Bcm"]


def refuse(message):
    print(f"per_update.py: {message}", file=sys.stderr)
    sys.exit(2)


def read_counts(path, functions):
    """Sums of each event over the lines of each named function."""
    events = None
    totals = {f: {} for f in functions}
    current = None
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("events:"):
                events = line.split()[1:]
            elif line.startswith("fn="):
                name = line[3:]
                current = name if name in totals else None
            elif current and line[:1].isdigit():
                numbers = [int(x) for x in line.split()[1:]]
                for event, value in zip(events, numbers):
                    totals[current][event] = totals[current].get(event, 0) + value
    if events is None:
        refuse(f"{path}: no 'events:' line (not a cachegrind output)")
    missing = [e for e in EVENTS if e not in events]
    if missing:
        refuse(f"{path}: no {', '.join(missing)} (run with --cache-sim=yes --branch-sim=yes)")
    return totals


def read_updates(path):
    updates, scenes = 0.0, set()
    with open(path) as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            updates += int(row["contacts"]) * float(row["sweeps_per_step"]) * int(row["steps"])
            scenes.add(row["scene"])
    if not updates or len(scenes) != 1:
        refuse(f"{path}: expected the rows of one scene, found {sorted(scenes) or 'none'}")
    return updates, scenes.pop()


def main(argv):
    if len(argv) < 3:
        refuse("usage: " + __doc__.strip().splitlines()[2].strip())
    functions = argv[3:] or ["sweep_rows", "rcdContacts_SolveAccelerated"]
    totals = read_counts(argv[1], functions)
    updates, scene = read_updates(argv[2])
    print(f"{scene}: {updates:.4g} updates; per update:")
    print("function," + ",".join(EVENTS))
    summed = {e: 0 for e in EVENTS}
    for name in functions:
        if not totals[name]:
            refuse(f"{argv[1]}: no function '{name}' (inlined, or not run?)")
        for e in EVENTS:
            summed[e] += totals[name].get(e, 0)
        print(name + "," + ",".join(f"{totals[name].get(e, 0) / updates:.2f}" for e in EVENTS))
    print("sum," + ",".join(f"{summed[e] / updates:.2f}" for e in EVENTS))


if __name__ == "__main__":
    main(sys.argv)
