#!/usr/bin/env python3
"""Reads the per-sweep trace of residual-trace.patch (stderr lines
"Q sweep residual change") and prints, over the steps traced, the mean
sweeps a step and the first sweep whose natural-map residual was at or
below the tolerance.

    python3 trace.py TRACE [TOLERANCE]
"""
import statistics
import sys

tolerance = float(sys.argv[2]) if len(sys.argv) > 2 else 1e-4
steps, current = [], []
for line in open(sys.argv[1]):
    fields = line.split()
    if not fields or fields[0] != "Q":
        continue
    sweep = int(fields[1])
    if sweep == 1 and current:
        steps.append(current)
        current = []
    current.append((sweep, float(fields[2]), float(fields[3])))
if current:
    steps.append(current)
sweeps = [len(s) for s in steps]
first = [next((q[0] for q in s if q[1] <= tolerance), len(s)) for s in steps]
print(f"steps {len(steps)}: sweeps a step mean {statistics.mean(sweeps):.2f}, median {statistics.median(sweeps)}")
print(f"first sweep with residual <= {tolerance:g}: mean {statistics.mean(first):.2f}, median {statistics.median(first)}")
print(f"residual at the last sweep: median {statistics.median(s[-1][1] for s in steps):.3e}")
