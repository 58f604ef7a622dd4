#!/usr/bin/python3
"""bench/study_sample/estimate.py on synthetic folders whose answers are known.

A study of 4 cases: a (3,600 s, 1 million sweeps: 100,000 steps of 10), b
(10,800 s, 6 million: 200,000 of 30), c (7,200 s, 1 million) and d
(14,400 s, 3 million), 5.0 h on 2 cores as run. A sample of a and b at
1,800 and 5,400 s, with 360 and 1,080 s of settling (20 %), and 1.2 and 5
million sweeps. By the mean: 4 cases at 3,600 s on 2 cores, 2.0 h. By the
sweeps: 7,200 s over the study's 7 million sweeps of a and b (not the
sample's 6.2), times its 11 million, on 2 cores: 5,657 s, 1.6 h. mu*: a moves by
0.04 with errors 0.03 and 0.04 (combined 0.05: +0.8), b not at all (mean
+0.4). A sample case the study lacks, and a sample without cases, are
refused with status 2. Run by ctest; standard library only.
"""
import json
import os
import subprocess
import sys
import tempfile

from checks import check, failures

SOURCE = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SCRIPT = os.path.join(SOURCE, "bench", "study_sample", "estimate.py")


def case(folder, name, wall, steps, sweeps, mu_star, error, settle=None):
    os.makedirs(os.path.join(folder, "cases", name))
    summary = {"wall_time_s": wall, "steps": steps, "sweeps_mean": sweeps, "mu_star": mu_star,
               "mu_star_error": error}
    if settle is not None:
        summary["settle_wall_time_s"] = settle
    with open(os.path.join(folder, "cases", name, "summary.json"), "w") as f:
        json.dump(summary, f)


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as tmp:
    study, sample = os.path.join(tmp, "study"), os.path.join(tmp, "sample")
    case(study, "a", 3600.0, 100000, 10.0, 0.30, 0.03)
    case(study, "b", 10800.0, 200000, 30.0, 0.50, 0.006)
    case(study, "c", 7200.0, 100000, 10.0, 0.40, 0.01)
    case(study, "d", 14400.0, 100000, 30.0, 0.60, 0.01)
    case(sample, "a", 1800.0, 100000, 12.0, 0.34, 0.04, settle=360.0)
    case(sample, "b", 5400.0, 200000, 25.0, 0.50, 0.008, settle=1080.0)
    # An interrupted case has no summary.json and must not count.
    os.makedirs(os.path.join(sample, "cases", "pending"))
    run = run_script(sample, "--study-dir", study, "--cores", "2")
    out = run.stdout
    print(out)
    check(run.returncode == 0, f"status {run.returncode}: {run.stderr}")
    check("sample: 2 cases, wall time 7200 s against 14400 s in the study (2.00 times less)" in out, "sample sums")
    check("sweeps of the runs 6.2 against 7.0 million" in out, "sweeps of the sample")
    check("settling: 20 % of the sample's wall time" in out, "settling share")
    check("mean +0.40, largest +0.8" in out, "mu* differences in errors")
    check("the whole grid, 4 cases on 2 cores: by the mean 2.0 h, by the sweeps 1.6 h (the study as run: 5.0 h)"
          in out, "the two estimates")

    case(sample, "e", 100.0, 10, 1.0, 0.1, 0.01)
    run = run_script(sample, "--study-dir", study)
    check(run.returncode == 2 and "case e is not in" in run.stderr, f"unknown case: {run.returncode} {run.stderr}")
    empty = os.path.join(tmp, "empty")
    os.makedirs(empty)
    run = run_script(empty, "--study-dir", study)
    check(run.returncode == 2 and "no cases/*/summary.json" in run.stderr, f"empty sample: {run.returncode}")

if failures:
    sys.exit(1)
print("estimate.py: all checks passed")
