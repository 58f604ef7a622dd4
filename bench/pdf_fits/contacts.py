#!/usr/bin/python3
"""The normal-force PDF's fit from a run's stored snapshots, with other
choices of the contacts that count and of the mean that normalises them.

    /usr/bin/python3 bench/pdf_fits/contacts.py DIR... > table.md

Each DIR is a run folder with snapshots/*.h5 (a study's case folder under
out/ keeps its last frame there). The frames are pooled and binned as
rcdForcePool_Pdf bins them (one bin below 10⁻³, 15 log bins to 1, 25
linear bins to the largest value; α and β fitted with the counts as
weights: docs/ANALYSIS.md), for:

- `disk-disk`: rollcd's set, the disk-disk contacts with f_n > 0, over
  their pooled mean;
- `with walls`: the wall contacts too;
- `frame means`: rollcd's set, each frame over its own mean.

With one frame the last two rows differ from the first by the walls alone.
Needs numpy and h5py (python3-numpy, python3-h5py).
"""
import glob
import math
import os
import sys

import h5py
import numpy as np


def frames(folder):
    """[(f_n of disk-disk contacts, f_n of wall contacts)] with f_n > 0, one per snapshot."""
    out = []
    for path in sorted(glob.glob(os.path.join(folder, "snapshots", "*.h5"))):
        with h5py.File(path, "r") as f:
            fn = np.asarray(f["contacts/normal_force"][:], dtype=float)
            i = np.asarray(f["contacts/body_i"][:])
            j = np.asarray(f["contacts/body_j"][:])
        wall = (i < 0) | (j < 0)
        carrying = fn > 0
        if np.any(carrying & ~wall):  # a frame with no disk-disk force has no mean of its own
            out.append((fn[carrying & ~wall], fn[carrying & wall]))
    return out


def fit(x):
    """(alpha, beta) of normalised values x, binned as rcdForcePool_Pdf bins them."""
    x_min, low, high = 1e-3, 15, 25
    x_max = float(x.max()) if x.max() > 1.0 else 2.0
    edges = np.concatenate(([0.0], x_min * np.exp(-math.log(x_min) * np.arange(low) / low),
                            1.0 + (x_max - 1.0) * np.arange(high) / high, [x_max]))
    counts, _ = np.histogram(x, bins=edges)
    density = counts / (len(x) * np.diff(edges))
    centre = np.where(np.arange(len(counts)) <= low, np.sqrt(edges[:-1] * edges[1:]), 0.5 * (edges[:-1] + edges[1:]))

    def slope(first, last, log_x):
        b = np.arange(first, last + 1)
        b = b[counts[b] > 0]
        if len(b) < 2:
            return None
        u = np.log(centre[b]) if log_x else centre[b]
        v, w = np.log(density[b]), counts[b].astype(float)
        um, vm = np.average(u, weights=w), np.average(v, weights=w)
        return float(np.sum(w * (u - um) * (v - vm)) / np.sum(w * (u - um) ** 2))

    a, b = slope(1, low, True), slope(low + 1, len(counts) - 1, False)
    return (None if a is None else -a), (None if b is None else -b)


def show(x):
    return "—" if x is None else f"{x:.2f}"


def main():
    if len(sys.argv) < 2:
        print("usage: contacts.py DIR...", file=sys.stderr)
        return 2
    print("| case | frames | contacts in the set | of them at the walls | set | αn | βn |")
    print("|---|---|---|---|---|---|---|")
    for folder in sys.argv[1:]:
        data = frames(folder)
        if not data:
            print(f"contacts.py: {folder}: no snapshots/*.h5", file=sys.stderr)
            return 2
        disks = np.concatenate([d for d, _ in data])
        walls = np.concatenate([w for _, w in data])
        both = np.concatenate((disks, walls))
        per_frame = np.concatenate([d / d.mean() for d, _ in data])
        name = os.path.basename(os.path.normpath(folder))
        for label, x, at_walls in (("disk-disk", disks / disks.mean(), 0), ("with walls", both / both.mean(), len(walls)),
                                   ("frame means", per_frame, 0)):
            a, b = fit(x)
            print(f"| {name} | {len(data)} | {len(x)} | {at_walls} | {label} | {show(a)} | {show(b)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
