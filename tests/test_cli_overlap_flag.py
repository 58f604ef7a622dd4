#!/usr/bin/python3
"""A run whose largest overlap passes the bound of 1e-3 <d> is flagged, not
stopped: summary.json's max_overlap_above_bound and the closing solver line
say so. A 20-disk sample whose solver stops after two sweeps a step (an
overlap of a few 1e-3 <d>) passes it, a 60-disk sample solved to the
tolerance does not.

Run by ctest (ROLLCD_BIN set); Python standard library only.
"""
import json
import os
import subprocess
import tempfile

from checks import check, failures

BIN = os.environ["ROLLCD_BIN"]

with tempfile.TemporaryDirectory() as work:
    for disks, sweeps, above in [(20, 2, True), (60, 1000, False)]:
        folder = os.path.join(work, str(disks))
        p = subprocess.run([BIN, "shear", "--set", f"sample.n_particles={disks}", "--set", "shear.strain=0.05",
                            "--set", "shear.inertial_number=1e-2", "--set", f"solver.max_sweeps={sweeps}", "--quiet",
                            "-o", folder],
                           capture_output=True, text=True, timeout=300)
        check(p.returncode == 0, f"{disks} disks: status {p.returncode}, {p.stderr}")
        summary = json.load(open(os.path.join(folder, "summary.json")))
        check(summary["max_overlap_above_bound"] is above and (summary["max_overlap"] > 1e-3) is above,
              f"{disks} disks: flag {summary['max_overlap_above_bound']}, overlap {summary['max_overlap']}")
        line = [line for line in p.stdout.splitlines() if line.startswith("solver:")]
        check(len(line) == 1 and ("above the bound of 1e-3 <d>" in line[0]) is above, f"{disks} disks: {line}")

print("test_cli_overlap_flag:", "FAIL" if failures else "ok")
raise SystemExit(1 if failures else 0)
