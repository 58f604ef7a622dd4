"""Faults during a shear run end in one clear line and a non-zero exit
status, keep the last good checkpoint, and never leave a result file under
its final name: a runaway disk and a stuck solver (the fault checks with
tight limits), a full disk and a read-only folder (small tmpfs mounts; those
cases are skipped where mounting is not allowed), and figures that cannot
be drawn at the very end (no gnuplot on the PATH): that run leaves no
summary.json, which is what marks a case finished for a sweep, and resumes
from its checkpoint to the results of an uninterrupted run."""
import os
import shutil
import subprocess
import sys
import tempfile

from checks import check, failures

BIN = os.environ["ROLLCD_BIN"]
BASE = ["--set", "sample.n_particles=60", "--set", "shear.inertial_number=1e-2", "--set", "shear.strain=0.2",
        "--set", "output.snapshot_strain=0.02"]
RESULTS = ["summary.json", "timeseries.csv"]


def shear(folder, extra, environment=None):
    p = subprocess.run([BIN, "shear"] + BASE + extra + ["-o", folder], capture_output=True, text=True,
                       env=environment)
    # Off a terminal the run reports progress on stderr too (output.progress_seconds);
    # the fault's own report is every other line.
    return p.returncode, [line for line in p.stderr.strip().splitlines() if not line.startswith("progress: ")]


def no_results(folder, label):
    for name in RESULTS:
        check(not os.path.exists(os.path.join(folder, name)), f"{label}: no {name}")


def result_lines(folder, name):
    """A result file's lines but its wall time, or None without the file."""
    path = os.path.join(folder, name)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return [line for line in f if "wall_time_s" not in line]


def mount_tmpfs(path, options):
    os.makedirs(path, exist_ok=True)
    return subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", path],
                          capture_output=True).returncode == 0


def main():
    work = tempfile.mkdtemp(prefix="rollcd-faults-")
    skipped = 0
    try:
        for name, extra, words in [
            ("runaway", ["--set", "faults.max_speed=1e-9"], ["runaway velocity", "largest disk speed"]),
            ("stuck", ["--set", "solver.max_sweeps=1", "--set", "faults.max_nonconverged_streak=5"],
             ["solver not converging", "steps in a row 5"]),
        ]:
            folder = os.path.join(work, name)
            code, lines = shear(folder, extra)
            print(name, code, lines)
            check(code == 1, f"{name}: exit status 1 (got {code})")
            check(len(lines) == 1 and all(w in lines[0] for w in words) and "step" in lines[0],
                  f"{name}: one line naming the fault, the step and the quantity")
            check(os.path.exists(os.path.join(folder, "checkpoint.h5")), f"{name}: the checkpoint is kept")
            no_results(folder, name)

        folder = os.path.join(work, "figures")
        empty_path = os.path.join(work, "no-gnuplot")
        os.makedirs(empty_path)
        code, lines = shear(folder, [], dict(os.environ, PATH=empty_path))
        print("figures", code, lines)
        check(code == 1, f"figures: exit status 1 (got {code})")
        check(len(lines) == 1 and "figures" in lines[0] and "gnuplot" in lines[0],
              f"figures: one line naming the figures and gnuplot: {lines}")
        check(os.path.exists(os.path.join(folder, "checkpoint.h5")), "figures: the checkpoint is kept")
        no_results(folder, "figures")
        resumed = subprocess.run([BIN, "resume", folder], capture_output=True, text=True)
        reference = os.path.join(work, "reference")
        code_reference, _ = shear(reference, [])
        check(resumed.returncode == 0 and code_reference == 0,
              f"figures: resumed ({resumed.returncode}: {resumed.stderr.strip()}) and reference ({code_reference}) finish")
        for name in RESULTS:
            resumed_lines = result_lines(folder, name)
            check(resumed_lines is not None and resumed_lines == result_lines(reference, name),
                  f"figures: the resumed {name} equals the uninterrupted run's")

        full = os.path.join(work, "full")
        if mount_tmpfs(full, "size=96k"):
            try:
                # HDF5 1.10 leaks its in-memory file when creating it fails
                # (inside libhdf5 only; cf. tests/test_io_snapshot.c).
                suppressions = os.path.join(work, "lsan.supp")
                with open(suppressions, "w") as f:
                    f.write("leak:libhdf5\n")
                environment = dict(os.environ, LSAN_OPTIONS=f"suppressions={suppressions}:print_suppressions=0")
                code, lines = shear(os.path.join(full, "run"), [], environment)
                print("full disk", code, lines)
                check(code != 0, "full disk: non-zero exit status")
                check(len(lines) == 1 and "No space left on device" in lines[0],
                      f"full disk: one line saying what could not be written: {lines}")
                no_results(os.path.join(full, "run"), "full disk")
            finally:
                subprocess.run(["umount", full])
        else:
            skipped += 1
            print("full disk: skipped (cannot mount a tmpfs here)")

        readonly = os.path.join(work, "readonly")
        if mount_tmpfs(readonly, "ro,size=64k"):
            try:
                code, lines = shear(os.path.join(readonly, "run"), [])
                print("read-only", code, lines)
                check(code == 2, f"read-only: exit status 2 (got {code})")
                check(len(lines) == 1 and "Read-only file system" in lines[0], f"read-only: one line: {lines}")
                check(not os.path.exists(os.path.join(readonly, "run")), "read-only: nothing created")
            finally:
                subprocess.run(["umount", readonly])
        else:
            skipped += 1
            print("read-only: skipped (cannot mount a tmpfs here)")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("test_cli_faults:", "FAILED" if failures else "passed", f"({len(failures)} failures, {skipped} skipped)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
