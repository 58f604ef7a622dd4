#!/usr/bin/python3
"""Progress off a terminal: `rollcd shear` into a pipe prints a line on
stderr at the first measurement and then every output.progress_seconds
(strain, mu*, steps, sweeps a step, time used and left, never negative),
and while settling a line every output.progress_seconds (step, the top
wall's move against the criterion); none with output.progress_seconds = 0
or with --quiet, and its stdout report is the same in all three.

Run by ctest (ROLLCD_BIN set); Python standard library only.
"""
import os
import re
import subprocess
import tempfile

from checks import check, failures

BIN = os.environ["ROLLCD_BIN"]
BASE = ["--set", "sample.n_particles=60", "--set", "shear.inertial_number=1e-2", "--set", "shear.strain=0.3",
        "--set", "output.sample_strain=0.005"]
LINE = re.compile(r"^progress: strain (\S+) / 0\.3000, mu\* \S+, (\d+) steps, \S+ sweeps a step, "
                  r"(\d+) s used, (-?\d+) s left$")
SETTLING = re.compile(r"^settling: step (\d+) \(at most 30000\), the top wall moved (\S+) d over the last "
                      r"interval \(at rest below 1e-04\), (\d+) s used$")


def shear(folder, extra):
    p = subprocess.run([BIN, "shear"] + BASE + extra + ["-o", folder], capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr.splitlines()


with tempfile.TemporaryDirectory() as work:
    code, out_every, lines = shear(os.path.join(work, "every"), ["--set", "output.progress_seconds=1e-6"])
    check(code == 0, f"status {code}")
    settling = [SETTLING.match(line) for line in lines if line.startswith("settling:")]
    check(len(settling) >= 2 and all(settling), f"settling lines: {lines[:2]}")
    steps = [int(m.group(1)) for m in settling if m]
    check(steps == sorted(steps) and all(step % 300 == 0 for step in steps), f"settling steps: {steps}")
    check(all(not line.startswith("settling:") for line in lines[len(settling):]),
          "settling lines come before the shear's")
    lines = lines[len(settling):]
    matched = [LINE.match(line) for line in lines]
    check(len(lines) >= 10 and all(matched), f"a progress line at every measurement here: {lines[:3]}")
    strains = [float(m.group(1)) for m in matched if m]
    check(strains == sorted(strains) and strains and abs(strains[0] - 0.005) < 0.002,
          f"the first at the first measurement, then in order: {strains[:3]}")
    check(all(int(m.group(4)) >= 0 for m in matched if m), "time left never negative")

    code, out_default, lines = shear(os.path.join(work, "default"), [])
    check(code == 0 and len(lines) >= 1 and all(LINE.match(line) for line in lines) and len(lines) <= 3,
          f"by default one line at the first measurement, then one a minute: {lines}")

    for name, extra in [("off", ["--set", "output.progress_seconds=0"]), ("quiet", ["--quiet"])]:
        code, out, lines = shear(os.path.join(work, name), extra)
        check(code == 0 and lines == [], f"{name}: no progress: {lines}")
        def strip(text, folder):
            return [line.replace(folder, "DIR") for line in text.splitlines()
                    if "s (settling" not in line and "settled in" not in line]
        check(strip(out, os.path.join(work, name)) == strip(out_default, os.path.join(work, "default")),
              f"{name}: the same report")

print("test_cli_progress:", "FAIL" if failures else "ok")
raise SystemExit(1 if failures else 0)
