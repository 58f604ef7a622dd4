#!/usr/bin/python3
"""bench/study_cost.py on two synthetic cases whose costs are known.

Case A: 100 s, 1,000 steps, 10 sweeps a step (1e-2 s a sweep), 5 steps at
the limit of 100 sweeps; case B: 300 s, 2,000 steps, 30 sweeps a step
(5e-3 s a sweep), 10 at the limit. Mean 200 s a case,
so a 36-case grid on 2 cores takes 1 h, and half an hour needs 2 times
less. Then B's summary splits its 300 s into 100 s of settling and 200 s
of shear, and a sweep's cost must come from the 200 s. A folder without
cases is refused with status 2. Then the time left on a
small grid (--study), worked out by hand below. Run by ctest;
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


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as tmp:
    for name, wall, steps, sweeps, limited in (("a", 100.0, 1000, 10.0, 5), ("b", 300.0, 2000, 30.0, 10)):
        os.makedirs(os.path.join(tmp, "cases", name))
        with open(os.path.join(tmp, "cases", name, "summary.json"), "w") as f:
            json.dump({"wall_time_s": wall, "steps": steps, "sweeps_mean": sweeps, "nonconverged_steps": limited}, f)
        with open(os.path.join(tmp, "cases", name, "config.ini"), "w") as f:
            f.write("# resolved\n[solver]\ntime_step = 0.01\nmax_sweeps = 100 ; limit\n[output]\nmax_sweeps_x = 3\n")
    # An interrupted case has no summary.json and must not count.
    os.makedirs(os.path.join(tmp, "cases", "pending"))
    run = run_script(tmp, "--cores", "2", "--hours", "0.5", "--grid", "36")
    out = run.stdout
    print(out)
    check(run.returncode == 0, f"status {run.returncode}: {run.stderr}")
    check("finished cases: 2" in out, "two finished cases")
    check("mean 200 s, 100-300 s; all of them 0.1 h on 2 cores" in out, "mean, range and sum of the wall times")
    check("steps a case: mean 1500" in out, "mean steps")
    check("sweeps a step: mean 20.0, 10.0-30.0" in out, "mean sweeps a step")
    check("mean 0.0075 s" in out, "mean wall time a sweep")
    check("grid of 36 cases on 2 cores: 1.0 h; 0.5 h needs 2.0 times less" in out, "projection")
    # 15 of 3,000 steps at the limit of 100 sweeps: 1,500 of 70,000 sweeps.
    check("steps at the sweep limit: 0.5 % of the steps, at least 2.1 % of the sweeps" in out, "sweep-limit share")
    # Where a summary splits its wall time, a sweep costs the shear's part:
    # case B's 300 s become 200 s of shear over 60,000 sweeps (3.33e-3 s a
    # sweep, mean 6.67e-3 with A's 1e-2); the cases' wall times stay whole.
    with open(os.path.join(tmp, "cases", "b", "summary.json"), "w") as f:
        json.dump({"wall_time_s": 300.0, "settle_wall_time_s": 100.0, "shear_wall_time_s": 200.0, "steps": 2000,
                   "sweeps_mean": 30.0, "nonconverged_steps": 10}, f)
    run = run_script(tmp, "--cores", "2", "--hours", "0.5", "--grid", "36")
    out = run.stdout
    print(out)
    check(run.returncode == 0, f"split summary: status {run.returncode}: {run.stderr}")
    check("mean 0.00667 s (the shear's own wall time in 1 of 2 cases, the whole run's in the others)" in out,
          "split summary: a sweep's cost from the shear's wall time")
    check("mean 200 s, 100-300 s" in out, "split summary: the cases' wall times stay whole")
    empty = os.path.join(tmp, "empty")
    os.makedirs(empty)
    run = run_script(empty)
    check(run.returncode == 2, f"empty folder: status {run.returncode}")
    check("no cases/*/summary.json" in run.stderr, "empty folder: message")

# The time left on a grid (--study): mu_s 0, 0.5, 1 by list, mu_r 0 to 0.1
# by step. Finished: A (0, 0) 3600 s and 1e6 sweeps, B (1, 0) 10800 s and
# 3e6, C (0, 0.1) 7200 s and 4e6, C placed by its config.ini rather than its
# summary. (0.5, 0) and (0.5, 0.1) are one grid step from all three: 7200 s
# and 8/3e6 sweeps each; (1, 0.1) is one step from B only: 10800 s, 3e6.
# Left: 3 cases, 25200 s on 2 cores = 3.5 h; 8.33e6 sweeps at the finished
# cases' 21600 s / 8e6 = 2700 us a sweep = 3.1 h. The whole-map mean would
# give 3 x 7200 s / 2 = 3.0 h instead.
with tempfile.TemporaryDirectory() as tmp:
    cases = (("a", 0.0, 0.0, 3600.0, 1000, True), ("b", 1.0, 0.0, 10800.0, 3000, True),
             ("c", 0.0, 0.1, 7200.0, 4000, False))
    for name, mu_s, mu_r, wall, steps, in_summary in cases:
        os.makedirs(os.path.join(tmp, "cases", name))
        summary = {"wall_time_s": wall, "steps": steps, "sweeps_mean": 1000.0}
        if in_summary:
            summary.update(mu_s=mu_s, mu_r=mu_r)
        with open(os.path.join(tmp, "cases", name, "summary.json"), "w") as f:
            json.dump(summary, f)
        with open(os.path.join(tmp, "cases", name, "config.ini"), "w") as f:
            f.write("[material]\nwall_mu_s = 10\n" + ("" if in_summary else f"mu_s = {mu_s}\nmu_r = {mu_r}\n"))
    study = os.path.join(tmp, "study.ini")
    with open(study, "w") as f:
        f.write("[study]\nname = grid\nmu_s_list = 0, 0.5, 1\nmu_r_from = 0\nmu_r_to = 0.1\nmu_r_step = 0.1\n"
                "[material]\nmu_s = 9\n")
    run = run_script(tmp, "--study", study)
    out = run.stdout
    print(out)
    check(run.returncode == 0, f"grid: status {run.returncode}: {run.stderr}")
    check("grid of 6 cases on 2 cores: 6.0 h" in out, "grid: its size from the study file")
    check("all of them 3.0 h on 2 cores" in out, "grid: the finished cases' wall time")
    check("mu_s = 0: 2 cases, mean 5400 s, 2.50 million sweeps, 2160 us" in out, "grid: the mu_s = 0 line")
    check("mu_s = 1: 1 case, mean 10800 s, 3.00 million sweeps, 3600 us" in out, "grid: the mu_s = 1 line")
    check("left: 3 cases, 3.5 h on 2 cores" in out, "grid: wall time left by nearest cases")
    check("8 million sweeps, 3.1 h at 2700 us a sweep" in out, "grid: sweeps left at the overall rate")
    # A study file without the mu_r axis, and a finished case off the grid.
    with open(study, "w") as f:
        f.write("[study]\nmu_s_list = 0, 0.5, 1\nmu_r_from = 0\nmu_r_step = 0.1\n")
    run = run_script(tmp, "--study", study)
    check(run.returncode == 2, f"no mu_r_to: status {run.returncode}")
    check(f"{study}: [study] has no mu_r_list and no mu_r_to" in run.stderr, f"no mu_r_to: message {run.stderr!r}")
    with open(study, "w") as f:
        f.write("[study]\nmu_s_list = 0, 1\nmu_r_list = 0\n")
    run = run_script(tmp, "--study", study)
    check(run.returncode == 2, f"off the grid: status {run.returncode}")
    check("mu_s = 0, mu_r = 0.1 is not on its grid" in run.stderr, f"off the grid: message {run.stderr!r}")

if failures:
    sys.exit(1)
print("study_cost.py: all checks passed")
