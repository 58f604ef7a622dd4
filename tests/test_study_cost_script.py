#!/usr/bin/python3
"""bench/study_cost.py on two synthetic cases whose costs are known.

Case A: 100 s, 1,000 steps, 10 sweeps a step (1e-2 s a sweep), 5 steps at
the limit of 100 sweeps; case B: 300 s, 2,000 steps, 30 sweeps a step
(5e-3 s a sweep), 10 at the limit. Mean 200 s a case,
so a 36-case grid on 2 cores takes 1 h, and half an hour needs 2 times
less. A folder without cases is refused with status 2. Run by ctest;
standard library only.
"""
import json
import os
import subprocess
import sys
import tempfile

from checks import check, failures

SOURCE = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SCRIPT = os.path.join(SOURCE, "bench", "study_cost.py")


with tempfile.TemporaryDirectory() as tmp:
    for name, wall, steps, sweeps, limited in (("a", 100.0, 1000, 10.0, 5), ("b", 300.0, 2000, 30.0, 10)):
        os.makedirs(os.path.join(tmp, "cases", name))
        with open(os.path.join(tmp, "cases", name, "summary.json"), "w") as f:
            json.dump({"wall_time_s": wall, "steps": steps, "sweeps_mean": sweeps, "nonconverged_steps": limited}, f)
        with open(os.path.join(tmp, "cases", name, "config.ini"), "w") as f:
            f.write("# resolved\n[solver]\ntime_step = 0.01\nmax_sweeps = 100 ; limit\n[output]\nmax_sweeps_x = 3\n")
    # An interrupted case has no summary.json and must not count.
    os.makedirs(os.path.join(tmp, "cases", "pending"))
    run = subprocess.run([sys.executable, SCRIPT, tmp, "--cores", "2", "--hours", "0.5", "--grid", "36"],
                         capture_output=True, text=True)
    out = run.stdout
    print(out)
    check(run.returncode == 0, f"status {run.returncode}: {run.stderr}")
    check("finished cases: 2" in out, "two finished cases")
    check("mean 200 s, 100-300 s" in out, "mean and range of the wall times")
    check("steps a case: mean 1500" in out, "mean steps")
    check("sweeps a step: mean 20.0, 10.0-30.0" in out, "mean sweeps a step")
    check("mean 0.0075 s" in out, "mean wall time a sweep")
    check("grid of 36 cases on 2 cores: 1.0 h; 0.5 h needs 2.0 times less" in out, "projection")
    # 15 of 3,000 steps at the limit of 100 sweeps: 1,500 of 70,000 sweeps.
    check("steps at the sweep limit: 0.5 % of the steps, at least 2.1 % of the sweeps" in out, "sweep-limit share")
    empty = os.path.join(tmp, "empty")
    os.makedirs(empty)
    run = subprocess.run([sys.executable, SCRIPT, empty], capture_output=True, text=True)
    check(run.returncode == 2, f"empty folder: status {run.returncode}")
    check("no cases/*/summary.json" in run.stderr, "empty folder: message")

if failures:
    sys.exit(1)
print("study_cost.py: all checks passed")
