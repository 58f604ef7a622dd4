#!/usr/bin/python3
"""bench/variants/validate_pairs.py on two synthetic validate-quick folders:
the rows' differences, error ratios and wall-time ratios are known; folders
without runs, or with a pair in one of them only, are refused with status 2.
Run by ctest; standard library only.
"""
import json
import os
import subprocess
import sys
import tempfile

from checks import check, failures

SOURCE = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SCRIPT = os.path.join(SOURCE, "bench", "variants", "validate_pairs.py")


def write(folder, mu_s, mu_r, mu_star, error, sweeps, limit, overlap, shear):
    run = os.path.join(folder, f"mus_{mu_s:g}-mur_{mu_r:g}")
    os.makedirs(run)
    with open(os.path.join(run, "summary.json"), "w") as f:
        json.dump({"mu_s": mu_s, "mu_r": mu_r, "mu_star": mu_star, "mu_star_error": error, "sweeps_mean": sweeps,
                   "nonconverged_steps": limit, "max_overlap": overlap, "shear_wall_time_s": shear}, f)


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as work:
    first, second = os.path.join(work, "first"), os.path.join(work, "second")
    write(first, 0.4, 0.1, 0.50, 0.03, 110.0, 5, 2e-4, 20.0)
    write(second, 0.4, 0.1, 0.46, 0.04, 100.0, 7, 1e-4, 30.0)
    write(first, 0.0, 0.0, 0.10, 0.006, 90.0, 0, 3e-4, 10.0)
    write(second, 0.0, 0.0, 0.13, 0.008, 95.0, 2, 4e-4, 12.5)
    r = run_script(first, second)
    check(r.returncode == 0, f"two folders: status {r.returncode}, {r.stderr}")
    rows = r.stdout.splitlines()[2:]
    check(len(rows) == 2, f"two rows, got {rows}")
    if len(rows) == 2:
        check(rows[0].startswith("| (0, 0) | 0.100 ± 0.006 | 0.130 ± 0.008 | -0.030 / 0.010 (-3.0) | 90.0 / 95.0 | 0 / 2 |"),
              f"(0, 0) row: {rows[0]}")
        check(rows[0].endswith("| 12.5 / 10.0 s = 1.25 |"), f"(0, 0) wall time: {rows[0]}")
        check("| +0.040 / 0.050 (+0.8) | 110.0 / 100.0 | 5 / 7 | 0.0002 / 0.0001 | 30.0 / 20.0 s = 1.50 |" in rows[1],
              f"(0.4, 0.1) row: {rows[1]}")
    write(first, 0.8, 0.0, 0.3, 0.01, 170.0, 9, 1e-4, 40.0)
    r = run_script(first, second)
    check(r.returncode == 2 and "mus_0.8-mur_0" in r.stderr, f"a pair in one folder: {r.returncode}, {r.stderr}")
    empty = os.path.join(work, "empty")
    os.makedirs(empty)
    r = run_script(empty, second)
    check(r.returncode == 2 and "no runs" in r.stderr, f"no runs: {r.returncode}, {r.stderr}")
    r = run_script(first)
    check(r.returncode == 2, f"one folder: {r.returncode}")

print("test_validate_pairs_script:", "FAIL" if failures else "ok")
sys.exit(1 if failures else 0)
