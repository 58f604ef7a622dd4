#!/usr/bin/python3
"""bench/pdf_fits/contacts.py on snapshots whose normal forces are drawn
from a density with known exponents.

P ∝ x^-0.3 below 1 and exp(β(1 - x)) above, with β = 1/sqrt(1/0.7 - 1/1.7)
so that the mean is exactly 1 (as tests/test_analysis_pdf.c draws them):
two frames of 10⁵ disk-disk contacts, the second scaled by 2, so that only
each frame over its own mean gives the density back; and a few wall
contacts. Run by ctest; needs numpy and h5py."""
import math
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

from checks import check, check_refused, finish

SOURCE = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SCRIPT = os.path.join(SOURCE, "bench", "pdf_fits", "contacts.py")
ALPHA = 0.3
BETA = 1.0 / math.sqrt(1.0 / (1.0 - ALPHA) - 1.0 / (2.0 - ALPHA))


def draw(rng, n):
    low_mass, high_mass = 1.0 / (1.0 - ALPHA), 1.0 / BETA
    below = rng.random(n) < low_mass / (low_mass + high_mass)
    u = rng.random(n)
    return np.where(below, u ** (1.0 / (1.0 - ALPHA)), 1.0 - np.log(1.0 - u) / BETA)


def write(path, disks, walls):
    n = len(disks) + len(walls)
    with h5py.File(path, "w") as f:
        f["contacts/normal_force"] = np.concatenate((disks, walls, [0.0]))
        f["contacts/body_i"] = np.concatenate((np.arange(len(disks)), -np.ones(len(walls)), [5])).astype(np.int64)
        f["contacts/body_j"] = np.concatenate((np.arange(len(disks)) + 1, np.arange(len(walls)), [6])).astype(np.int64)
    return n


def main():
    rng = np.random.default_rng(7)
    work = tempfile.mkdtemp(prefix="rollcd-contacts-")
    os.makedirs(os.path.join(work, "run", "snapshots"))
    write(os.path.join(work, "run", "snapshots", "snapshot_00000.h5"), draw(rng, 100000), np.full(50, 3.0))
    write(os.path.join(work, "run", "snapshots", "snapshot_00001.h5"), 2.0 * draw(rng, 100000), np.full(50, 6.0))
    result = subprocess.run([sys.executable, SCRIPT, os.path.join(work, "run")], capture_output=True, text=True)
    check(result.returncode == 0, f"exit 0, got {result.returncode}: {result.stderr}")
    rows = {}
    for line in result.stdout.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 7 and cells[0] == "run":
            rows[cells[4]] = cells
    check(set(rows) == {"disk-disk", "with walls", "frame means"}, f"three rows: {sorted(rows)}")
    # The zero-force contact is left out; the walls' 100 join the second set only.
    for label, counts in (("disk-disk", ("2", "200000", "0")), ("with walls", ("2", "200100", "100")),
                          ("frame means", ("2", "200000", "0"))):
        check(label in rows and tuple(rows[label][1:4]) == counts, f"{label}: counts {rows.get(label)}")
    if "frame means" in rows:
        a, b = rows["frame means"][5:]
        check(abs(float(a) - ALPHA) < 0.03 and abs(float(b) - BETA) / BETA < 0.03,
              f"frame means give the density back: {a} {b} against {ALPHA} {BETA:.3f}")
    if "disk-disk" in rows:
        # Two frames at scales 1 and 2 over their pooled mean 1.5 are a broader mixture.
        check(float(rows["disk-disk"][6]) < 0.95 * BETA, f"pooled mean of mixed scales broadens: {rows['disk-disk']}")
    bad = subprocess.run([sys.executable, SCRIPT, work], capture_output=True, text=True)
    check_refused(bad, "no snapshots", "a folder without snapshots")
    return finish("test_pdf_contacts_script", work, result.stdout)


if __name__ == "__main__":
    sys.exit(main())
