#!/usr/bin/python3
"""A mistyped command gets one line and exit status 2, with the nearest
command when it is a typo of one ("did you mean shear?"), and a pointer to
--help otherwise; --help and --version still answer with status 0; rollcd
analyze on a folder that is not a run says so in one line.

Run by ctest (ROLLCD_BIN set); Python standard library only.
"""
import os
import subprocess
import tempfile

from checks import check, failures

BIN = os.environ["ROLLCD_BIN"]

for typed, hint in [("sheer", "did you mean shear?"), ("resme", "did you mean resume?"), ("swep", "did you mean sweep?"),
                    ("export-problme", "did you mean export-problem?"), ("frobnicate", "rollcd --help lists")]:
    r = subprocess.run([BIN, typed], capture_output=True, text=True, timeout=60)
    lines = r.stderr.splitlines()
    check(r.returncode == 2 and len(lines) == 1 and f"unknown command '{typed}'" in lines[0] and hint in lines[0]
          and r.stdout == "", f"{typed}: status {r.returncode}, {lines}")
# rollcd analyze on what is not a run folder says so.
with tempfile.TemporaryDirectory() as work:
    for folder, why in [(os.path.join(work, "missing"), "no such folder"), (work, "no config.ini")]:
        r = subprocess.run([BIN, "analyze", folder], capture_output=True, text=True, timeout=60)
        lines = r.stderr.splitlines()
        check(r.returncode == 2 and len(lines) == 1 and f"{folder} is not a run folder ({why}" in lines[0],
              f"analyze {folder}: status {r.returncode}, {lines}")
for flag in ["--help", "--version"]:
    r = subprocess.run([BIN, flag], capture_output=True, text=True, timeout=60)
    check(r.returncode == 0 and r.stdout, f"{flag}: status {r.returncode}")

print("test_cli_commands:", "FAIL" if failures else "ok")
raise SystemExit(1 if failures else 0)
