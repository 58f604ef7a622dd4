"""rollcd resume DIR --strain G: a finished run extended to a larger strain
ends as a run to G from the start would, bit for bit: the same time
series, summary (wall times aside), configuration and last snapshot. It
goes on from the run's checkpoint before its steady window
(checkpoint_transient.h5); without one, or with G not beyond the run's
strain, it is refused with exit status 2.

Run by ctest (ROLLCD_BIN set); needs h5py."""
import json
import os
import subprocess
import sys
import tempfile

try:
    import h5py
    import numpy
except ImportError:
    print("skipped: no h5py")
    sys.exit(77)

from checks import check, failures

BIN = os.environ["ROLLCD_BIN"]
SETTINGS = ["--set", "sample.n_particles=100", "--set", "sample.seed=4", "--set", "shear.inertial_number=1e-2",
            "--set", "output.checkpoint_strain=0.01", "--set", "output.snapshot_strain=0.02", "--quiet"]


def run(args):
    return subprocess.run([BIN] + args, capture_output=True, text=True, timeout=600)


def summary(folder):
    with open(os.path.join(folder, "summary.json")) as file:
        values = json.load(file)
    return {k: v for k, v in values.items() if not k.endswith("wall_time_s") and k != "files"}


def read(folder, name):
    with open(os.path.join(folder, name), "rb") as file:
        return file.read()


def last_snapshot(folder):
    names = sorted(os.listdir(os.path.join(folder, "snapshots")))
    with h5py.File(os.path.join(folder, "snapshots", names[-1]), "r") as file:
        return names[-1], {f"{g}/{k}": numpy.array(file[g][k]) for g in ("disks", "contacts") for k in file[g]}


with tempfile.TemporaryDirectory() as work:
    short, whole = os.path.join(work, "short"), os.path.join(work, "whole")
    check(run(["shear", *SETTINGS, "--set", "shear.strain=0.1", "-o", short]).returncode == 0, "the run to 0.1")
    check(os.path.exists(os.path.join(short, "checkpoint_transient.h5")), "a checkpoint before the steady window")
    check(run(["shear", *SETTINGS, "--set", "shear.strain=0.2", "-o", whole]).returncode == 0, "the run to 0.2")
    extended = run(["resume", short, "--strain", "0.2"])
    check(extended.returncode == 0, f"resume --strain 0.2: {extended.returncode} {extended.stderr}")
    if extended.returncode == 0:
        check(summary(short) == summary(whole), "the summary is the run to 0.2's")
        check(read(short, "timeseries.csv") == read(whole, "timeseries.csv"), "the time series too")
        check(read(short, "config.ini") == read(whole, "config.ini"), "config.ini says 0.2")
        name_a, a = last_snapshot(short)
        name_b, b = last_snapshot(whole)
        check(name_a == name_b and a.keys() == b.keys() and all(numpy.array_equal(a[k], b[k]) for k in a),
              f"the last snapshot: {name_a}, {name_b}")
        check(sorted(os.listdir(os.path.join(short, "snapshots"))) == sorted(os.listdir(os.path.join(whole, "snapshots"))),
              "the same snapshots")
        again = run(["resume", short])
        check(again.returncode == 0 and "nothing to do" in again.stdout, "a plain resume of the finished run")
    p = run(["resume", short, "--strain", "0.15"])
    check(p.returncode == 2 and "is not beyond the run's strain 0.2" in p.stderr, f"a smaller strain: {p.stderr!r}")
    os.remove(os.path.join(whole, "checkpoint_transient.h5"))
    p = run(["resume", whole, "--strain", "0.3"])
    check(p.returncode == 2 and "no checkpoint from before its steady window" in p.stderr and
          os.path.exists(os.path.join(whole, "summary.json")), f"without the transient checkpoint: {p.stderr!r}")
    p = run(["resume", short, "--strain"])
    check(p.returncode == 2 and "--strain needs a value" in p.stderr, f"--strain alone: {p.stderr!r}")

print("test_cli_resume_strain:", "FAIL" if failures else "ok")
raise SystemExit(1 if failures else 0)
