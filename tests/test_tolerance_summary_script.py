#!/usr/bin/python3
"""bench/tolerance/summarise.py on synthetic runs whose statistics are known.

One pair (0.4, 0.5), two seeds at two tolerances: mu* 0.70 and 0.80 at
1e-4, 0.66 and 0.74 at 2e-5. So the means are 0.750 +- 0.050 and
0.700 +- 0.040 (standard error between the seeds), and the paired
differences -0.040 and -0.060 give -0.050 +- 0.010. An unfinished run
(.part, no summary) and the logs are ignored; a folder without runs is
refused with status 2. A folder of time-step pairs (mu* 0.70 at dt 0.01,
0.72 at dt 0.02, errors 0.02) gives the larger step's minus the smaller's,
+0.020, 0.7 times the combined error; a folder that mixes both kinds is
refused. Run by ctest; standard library only.
"""
import json
import os
import subprocess
import sys
import tempfile

from checks import check, failures

SOURCE = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SCRIPT = os.path.join(SOURCE, "bench", "tolerance", "summarise.py")


def write_run(folder, name, mu, k=0.1):
    os.makedirs(os.path.join(folder, name))
    with open(os.path.join(folder, name, "summary.json"), "w") as f:
        json.dump({"mu_star": mu, "mu_star_error": 0.02, "k": k, "k_error": None if k is None else 0.01,
                   "nonconverged_steps": 5, "steps": 100, "sweeps_mean": 50.0, "max_overlap": 1e-4,
                   "wall_time_s": 60.0}, f)
    open(os.path.join(folder, name + ".log"), "w").close()


with tempfile.TemporaryDirectory() as tmp:
    runs = {("1e-4", 1): 0.70, ("1e-4", 2): 0.80, ("2e-5", 1): 0.66, ("2e-5", 2): 0.74}
    for (tol, seed), mu in runs.items():
        write_run(tmp, f"mus0.4_mur0.5_tol{tol}_seed{seed}", mu)
    os.makedirs(os.path.join(tmp, "mus0.8_mur0.5_tol1e-4_seed1.part"))
    run = subprocess.run([sys.executable, SCRIPT, tmp], capture_output=True, text=True)
    out = run.stdout
    print(out)
    check(run.returncode == 0, f"status {run.returncode}: {run.stderr}")
    check(out.count("| 0.4 | 0.5 | 1e-4 | ") == 3, "two runs and one mean row at 1e-4")
    check("| 0.4 | 0.5 | 1e-4 | 2 | 0.750 ± 0.050 |" in out, "mean at 1e-4")
    check("| 0.4 | 0.5 | 2e-5 | 2 | 0.700 ± 0.040 |" in out, "mean at 2e-5")
    check("2e-5 − 1e-4: -0.040, -0.060 | 2 | -0.050 ± 0.010 |" in out, "paired differences")
    check("| 0.8 |" not in out, "the unfinished run is left out")
    empty = os.path.join(tmp, "empty")
    os.makedirs(empty)
    run = subprocess.run([sys.executable, SCRIPT, empty], capture_output=True, text=True)
    check(run.returncode == 2, f"empty folder: status {run.returncode}")
    check("no finished runs" in run.stderr, "empty folder: message")

    steps = os.path.join(tmp, "steps")
    write_run(steps, "mus0.4_mur0.5_dt0.01_seed1", 0.70)
    write_run(steps, "mus0.4_mur0.5_dt0.02_seed1", 0.72)
    # k of a frictionless sample is undefined (null in summary.json).
    write_run(steps, "mus0_mur0_dt0.01_seed1", 0.14, k=None)
    write_run(steps, "mus0_mur0_dt0.02_seed1", 0.15, k=None)
    run = subprocess.run([sys.executable, SCRIPT, steps], capture_output=True, text=True)
    print(run.stdout)
    check(run.returncode == 0, f"time steps: status {run.returncode}: {run.stderr}")
    check("| μs | μr | Δt | seed |" in run.stdout, "time steps: the column is Δt")
    check("0.02 − 0.01: +0.020 | 1 | +0.020 ± nan |" in run.stdout, "time steps: larger minus smaller")
    check("| 0.4 | 0.5 | 1 | mu_star | 0.7000 ± 0.0200 (0.01) | 0.7200 ± 0.0200 (0.02) | +0.0200 | +0.7 |"
          in run.stdout, "time steps: the pair side by side, in combined errors")
    check("| 0 | 0 | 1 | mu_star | 0.1400" in run.stdout and "| 0 | 0 | 1 | k |" not in run.stdout,
          "time steps: an undefined k is left out, the rest of its pair kept")
    write_run(steps, "mus0.4_mur0.5_tol1e-4_seed1", 0.70)
    run = subprocess.run([sys.executable, SCRIPT, steps], capture_output=True, text=True)
    check(run.returncode == 2, f"mixed kinds: status {run.returncode}")
    check("mixes tolerance and time-step pairs" in run.stderr, "mixed kinds: message")

if failures:
    sys.exit(1)
print("summarise.py: all checks passed")
