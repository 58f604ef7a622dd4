#!/usr/bin/env python3
"""A short shear run, its analysis and a refused configuration under
valgrind's memcheck: no invalid access, no use of uninitialised values, no
leak (valgrind --error-exitcode=99 --leak-check=full). Skipped (77) without
valgrind; ctest disables it in sanitizer builds, whose binaries valgrind
cannot run. Run by ctest (ROLLCD_BIN)."""
import os
import shutil
import subprocess
import sys
import tempfile
import time

BIN = os.environ.get("ROLLCD_BIN")
# Tens of disks, a few hundred steps: well under a minute under valgrind.
SHORT_RUN = ["--set", "sample.n_particles=30", "--set", "sample.settle_max_steps=200", "--set",
             "shear.strain=0.02", "--set", "shear.inertial_number=0.01", "--set", "output.sample_strain=0.002",
             "--set", "output.snapshot_strain=0.01"]


def memcheck(arguments, expected_status, work):
    valgrind = ["valgrind", "--error-exitcode=99", "--leak-check=full", "--show-leak-kinds=definite,possible",
                "--errors-for-leak-kinds=definite,possible", "--track-origins=yes", "--quiet"]
    started = time.time()
    r = subprocess.run(valgrind + [BIN] + arguments, cwd=work, capture_output=True, timeout=300)
    elapsed = time.time() - started
    err = r.stderr.decode("utf-8", "replace")
    ok = r.returncode == expected_status
    print("%s: exit %d (expected %d), %.1f s" % (" ".join(arguments[:2]), r.returncode, expected_status, elapsed))
    if not ok:
        print(err[-6000:])
    return ok


def main():
    if not BIN:
        print("test_valgrind_shear: ROLLCD_BIN must be set (ctest sets it)", file=sys.stderr)
        return 1
    if shutil.which("valgrind") is None:
        print("test_valgrind_shear: valgrind is not installed: skipped")
        return 77
    work = tempfile.mkdtemp(prefix="rollcd-valgrind-")
    try:
        with open(os.path.join(work, "bad.ini"), "w") as f:
            f.write("[sample]\nd_min = 2\nd_max = 1\n")
        ok = memcheck(["shear"] + SHORT_RUN + ["-o", "run"], 0, work)
        ok = memcheck(["analyze", "run"], 0, work) and ok
        ok = memcheck(["shear", "bad.ini", "-o", "never"], 2, work) and ok
        ok = not os.path.exists(os.path.join(work, "never")) and ok
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
