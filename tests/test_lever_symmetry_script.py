#!/usr/bin/python3
"""bench/lever/symmetry.py on two synthetic study tables whose mirrored
asymmetries are known: only the pairs finished in both count. Run by ctest;
standard library only."""
import csv
import os
import subprocess
import sys
import tempfile

from checks import check, check_refused, finish

SOURCE = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SCRIPT = os.path.join(SOURCE, "bench", "lever", "symmetry.py")


def write(path, points):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "mu_s", "mu_r", "status", "mu_star"])
        for k, (s, r, mu) in enumerate(points):
            w.writerow([f"c{k}", s, r, "done" if mu is not None else "pending", "" if mu is None else mu])


def main():
    work = tempfile.mkdtemp(prefix="rollcd-symmetry-")
    a, b = os.path.join(work, "a.csv"), os.path.join(work, "b.csv")
    # A: (0.2, 0.1) 0.40 / (0.1, 0.2) 0.30 (+0.10); (0.3, 0.2) twice, 0.50 and 0.54 / (0.2, 0.3) 0.55 (-0.03);
    # (0.1, 0.05) / (0.05, 0.1) below --min.
    # (0.5, 0.4) / (0.4, 0.5): finished in A, (0.4, 0.5) pending in B, so not a pair of both.
    write(a, [(0.2, 0.1, 0.40), (0.1, 0.2, 0.30), (0.3, 0.2, 0.50), (0.3, 0.2, 0.54), (0.2, 0.3, 0.55),
              (0.1, 0.05, 0.3), (0.05, 0.1, 0.2), (0.5, 0.4, 0.7), (0.4, 0.5, 0.6)])
    # B: (0.2, 0.1) 0.35 / (0.1, 0.2) 0.36 (-0.01); (0.3, 0.2) 0.50 / (0.2, 0.3) 0.48 (+0.02); (0.4, 0.3)
    # only in B; (0.1, 0.05) pending.
    write(b, [(0.2, 0.1, 0.35), (0.1, 0.2, 0.36), (0.3, 0.2, 0.50), (0.2, 0.3, 0.48), (0.4, 0.3, 0.6),
              (0.3, 0.4, 0.5), (0.1, 0.05, None), (0.05, 0.1, 0.2), (0.5, 0.4, 0.66), (0.4, 0.5, None)])
    result = subprocess.run([sys.executable, SCRIPT, "--labels", "A,B", a, b], capture_output=True, text=True)
    check(result.returncode == 0, f"exit 0, got {result.returncode}: {result.stderr}")
    for line in ["2 mirrored pairs (a > b ≥ 0.1) finished in all 2 tables",
                 "| (0.2, 0.1) | 0.10 | +0.100 | -0.010 |",
                 "| (0.3, 0.2) | 0.10 | -0.030 | +0.020 |",
                 "| A | 0.065 | +0.035 | 1 of 2 |",
                 "| B | 0.015 | +0.005 | 1 of 2 |"]:
        check(line in result.stdout, f"line {line!r} in:\n{result.stdout}")
    low = subprocess.run([sys.executable, SCRIPT, "--min", "0.05", a], capture_output=True, text=True)
    check("4 mirrored pairs (a > b ≥ 0.05) finished in all 1 tables" in low.stdout, f"--min 0.05: {low.stdout}")
    no_mu = os.path.join(work, "no-mu.csv")
    with open(no_mu, "w") as f:
        f.write("case,mu_s,mu_r,status\nc0,0.2,0.1,done\n")
    check_refused(subprocess.run([sys.executable, SCRIPT, no_mu], capture_output=True, text=True), "'mu_star'",
                  "a table without mu_star")
    check_refused(subprocess.run([sys.executable, SCRIPT, "--labels", "A", a, b], capture_output=True, text=True),
                  "--labels", "one label for two tables")
    check_refused(subprocess.run([sys.executable, SCRIPT, os.path.join(work, "none.csv")], capture_output=True,
                                 text=True), "none.csv", "a missing table")
    return finish("test_lever_symmetry_script", work)


if __name__ == "__main__":
    sys.exit(main())
