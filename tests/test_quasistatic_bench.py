#!/usr/bin/python3
"""The quasi-static benchmark (bench/quasistatic/) as a user runs it, on a
small sample: `prepare` writes a state image and what it measured, a state
that is not one is refused with status 2, `measure` shears it in windows and
writes one CSV row per window whose stages add up to no more than the step,
with the article case projected from the step and the settling, and
summarize.py turns the CSV into the table docs/PERFORMANCE.md shows.

Run by ctest (ROLLCD_QUASISTATIC_BIN, ROLLCD_SOURCE_DIR set); Python
standard library only.
"""
import csv
import os
import sys
import subprocess
import tempfile

from checks import check, failures

BIN = os.environ["ROLLCD_QUASISTATIC_BIN"]
SOURCE = os.environ["ROLLCD_SOURCE_DIR"]
STAGES = ["detect_ms", "build_ms", "solve_ms", "closing_ms", "residual_ms", "integrate_ms"]

with tempfile.TemporaryDirectory() as work:
    state = os.path.join(work, "state")
    r = subprocess.run([BIN, "prepare", "--disks", "60", "-o", state], capture_output=True, text=True, timeout=300)
    check(r.returncode == 0, f"prepare: status {r.returncode}, {r.stderr}")
    check("sheared at I = 0.0001" in r.stdout, f"prepare reports its shear: {r.stdout}")
    info = dict(line.split(" = ") for line in open(state + ".txt").read().splitlines())
    check(info["disks"] == "60" and float(info["settle_seconds"]) > 0, f"the state's record: {info}")

    bad = os.path.join(work, "bad")
    with open(bad, "wb") as f:
        f.write(b"not a state")
    r = subprocess.run([BIN, "measure", "--state", bad], capture_output=True, text=True, timeout=60)
    check(r.returncode == 2 and "not a state image" in r.stderr, f"a bad state: {r.returncode}, {r.stderr}")

    out = os.path.join(work, "bench.csv")
    r = subprocess.run([BIN, "measure", "--state", state, "--steps", "200", "--windows", "2", "--label", "t",
                        "--csv", out], capture_output=True, text=True, timeout=300)
    check(r.returncode == 0, f"measure: status {r.returncode}, {r.stderr}")
    rows = list(csv.DictReader(open(out)))
    check(len(rows) == 2 and [row["window"] for row in rows] == ["0", "1"], f"two windows: {rows}")
    for row in rows:
        step = float(row["step_ms"])
        stages = sum(float(row[s]) for s in STAGES)
        # Each value is printed to 1e-4 ms: seven roundings of 5e-5 at most.
        check(0 < stages <= step + 7 * 5e-5, f"the stages ({stages}) within the step ({step})")
        check(float(row["sweeps_per_step"]) >= 1, f"sweeps: {row['sweeps_per_step']}")
        hours = (float(row["settle_s"]) + 5e6 * step / 1e3) / 3600
        check(abs(hours - float(row["article_case_h"])) <= 0.006, f"the projection: {hours} {row['article_case_h']}")
        check(row["disks"] == "60" and row["variant"] == "coloured-accelerated", f"the run: {row}")

    r = subprocess.run([sys.executable, os.path.join(SOURCE, "bench", "quasistatic", "summarize.py"), out],
                       capture_output=True, text=True, timeout=60)
    lines = r.stdout.splitlines()
    check(r.returncode == 0 and len(lines) == 3 and lines[2].startswith("| t | 60 | 1 | 2 × 200 |"),
          f"summarize: {r.returncode}, {r.stdout}, {r.stderr}")

print("test_quasistatic_bench:", "FAIL" if failures else "ok")
raise SystemExit(1 if failures else 0)
