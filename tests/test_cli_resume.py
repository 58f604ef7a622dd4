"""rollcd resume: a shear run killed with SIGKILL at random moments (once
during its resumed run too), or stopped by SIGTERM, and resumed, ends with
the summary, time series, last snapshot and ParaView index of the
uninterrupted run (wall time aside); bad resumes exit with status 2."""
import glob
import json
import math
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy

from checks import check, failures

BIN = os.environ["ROLLCD_BIN"]
SETTINGS = ["--set", "sample.n_particles=100", "--set", "sample.seed=4", "--set", "shear.inertial_number=1e-2",
            "--set", "shear.strain=0.25", "--set", "output.checkpoint_strain=0.02",
            "--set", "output.snapshot_strain=0.05"]


def start(args, log):
    return subprocess.Popen([BIN] + args, stdout=log, stderr=subprocess.STDOUT)


def run(args, log_path):
    with open(log_path, "w") as log:
        return subprocess.run([BIN] + args, stdout=log, stderr=subprocess.STDOUT).returncode


def summary(folder):
    """summary.json without the wall times (wall_time_s and its parts) and
    the manifest of files (a carried folder lacks the snapshots written
    before its checkpoint; manifest() compares the lists)."""
    with open(os.path.join(folder, "summary.json")) as f:
        return {k: v for k, v in json.load(f).items() if not k.endswith("wall_time_s") and k != "files"}


def manifest(folder):
    """summary.json's list of the run's files."""
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f).get("files")


def settle_seconds_printed(log_path):
    """The settling time the first process printed on its sample line, or
    None if it was killed before settling ended."""
    with open(log_path) as f:
        found = re.search(r"settled in \d+ steps \(([0-9.]+) s\)", f.read())
    return float(found.group(1)) if found else None


def last_snapshot(folder):
    return sorted(glob.glob(os.path.join(folder, "snapshots", "*.h5")))[-1]


def same_hdf5(a, b):
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        names_a, names_b = [], []
        fa.visit(names_a.append)
        fb.visit(names_b.append)
        if names_a != names_b or dict(fa.attrs) != dict(fb.attrs):
            return False
        for name in names_a:
            oa, ob = fa[name], fb[name]
            if isinstance(oa, h5py.Dataset):
                if not numpy.array_equal(oa[()], ob[()], equal_nan=True):
                    return False
            if {k: str(v) for k, v in oa.attrs.items()} != {k: str(v) for k, v in ob.attrs.items()}:
                return False
    return True


def compare(reference, folder, label, first_log=None):
    check(os.path.exists(os.path.join(folder, "summary.json")), f"{label}: summary.json written")
    if failures and failures[-1].startswith(label):
        return
    check(summary(reference) == summary(folder), f"{label}: summary.json equals the uninterrupted run's")
    with open(os.path.join(folder, "summary.json")) as f:
        times = json.load(f)
    settle, shear, wall = times["settle_wall_time_s"], times["shear_wall_time_s"], times["wall_time_s"]
    check(0 < settle <= wall and math.isclose(settle + shear, wall, rel_tol=1e-9),
          f"{label}: the settling's wall time carried through the resumes ({settle}, {shear}, {wall})")
    printed = settle_seconds_printed(first_log) if first_log else None
    if printed is not None:
        check(abs(settle - printed) <= 0.0005 + 1e-9,
              f"{label}: the resumed summary's settling time is the first process's ({settle} against {printed})")
    for name in ["timeseries.csv", "particles.pvd", "contacts.pvd"]:
        with open(os.path.join(reference, name), "rb") as fa, open(os.path.join(folder, name), "rb") as fb:
            check(fa.read() == fb.read(), f"{label}: {name} equals the uninterrupted run's")
    check(os.path.basename(last_snapshot(reference)) == os.path.basename(last_snapshot(folder)),
          f"{label}: same snapshot count")
    check(same_hdf5(last_snapshot(reference), last_snapshot(folder)), f"{label}: last snapshot equal")
    check(not os.path.exists(os.path.join(folder, "timeseries.csv.partial")), f"{label}: partial series gone")


def rows(folder):
    try:
        with open(os.path.join(folder, "timeseries.csv.partial")) as f:
            return max(0, sum(1 for _ in f) - 1)
    except OSError:
        return 0


def stop_at(args, folder, at_rows, log_path, sig=signal.SIGKILL):
    """Starts the command and sends sig once the partial time series holds
    at_rows rows (0: as soon as the process runs), so that the moment
    depends on the run's progress, not on the machine's load."""
    with open(log_path, "w") as log:
        process = start(args, log)
        # Row 0: once the folder holds its config.ini (settling); a folder
        # killed before that holds no run to resume.
        while process.poll() is None and (rows(folder) < at_rows or
                                          not os.path.exists(os.path.join(folder, "config.ini"))):
            time.sleep(0.01)
        if process.poll() is None:
            process.send_signal(sig)
        return process.wait()


def main():
    work = tempfile.mkdtemp(prefix="rollcd-resume-")
    try:
        reference = os.path.join(work, "reference")
        check(run(["shear"] + SETTINGS + ["-o", reference], reference + ".log") == 0, "uninterrupted run")

        with open(os.path.join(reference, "timeseries.csv")) as f:
            total_rows = sum(1 for _ in f) - 1
        rng = random.Random(7)
        # SIGKILL at random moments of the run: during settling (before the
        # series has a row) and at random rows of the shear.
        for k, at_rows in enumerate([0] + sorted(rng.randint(1, total_rows - 2) for _ in range(2))):
            folder = os.path.join(work, f"kill{k}")
            stop_at(["shear"] + SETTINGS + ["-o", folder], folder, at_rows, folder + ".kill.log")
            # The sample line is printed before the checkpoint after
            # settling is written: a kill between the two leaves the line
            # but no checkpoint, and the resume settles again on its own
            # clock. Only a resumed checkpoint carries the first settling.
            had_checkpoint = os.path.exists(os.path.join(folder, "checkpoint.h5"))
            print(f"kill {k} at row {at_rows} of {total_rows}: checkpoint {'present' if had_checkpoint else 'absent'}")
            if k == 2:
                # Killed again while resuming, a few rows later.
                stop_at(["resume", folder], folder, min(at_rows + 3, total_rows - 1), folder + ".kill2.log")
            code = run(["resume", folder], folder + ".resume.log")
            check(code == 0, f"kill {k}: resume exits 0 (got {code})")
            compare(reference, folder, f"kill {k}", folder + ".kill.log" if had_checkpoint else None)

        # Killed after the last step, between renaming the series to
        # timeseries.csv and writing summary.json: the folder has a
        # checkpoint and the final series but no summary. (Found by
        # test_sweep_runs once the solver became fast enough to land the kill
        # there.)
        folder = os.path.join(work, "after_rename")
        shutil.copytree(reference, folder)
        os.remove(os.path.join(folder, "summary.json"))
        check(not os.path.exists(os.path.join(folder, "timeseries.csv.partial")), "after rename: no partial series")
        code = run(["resume", folder], folder + ".resume.log")
        check(code == 0, f"after rename: resume exits 0 (got {code})")
        compare(reference, folder, "after rename")

        # SIGTERM: a checkpoint, a clean exit with 128 + 15, and a resume.
        folder = os.path.join(work, "term")
        code = stop_at(["shear"] + SETTINGS + ["-o", folder], folder, total_rows // 2, folder + ".log",
                       signal.SIGTERM)
        with open(folder + ".log") as f:
            text = f.read()
        check(code == 128 + signal.SIGTERM, f"SIGTERM: exit status {code}")
        check("rollcd resume" in text, "SIGTERM: the message says how to continue")
        check(os.path.exists(os.path.join(folder, "checkpoint.h5")), "SIGTERM: checkpoint written")
        check(run(["resume", folder], folder + ".resume.log") == 0, "SIGTERM: resume exits 0")
        check(settle_seconds_printed(folder + ".log") is not None, "SIGTERM: the first process printed its settling")
        compare(reference, folder, "SIGTERM", folder + ".log")
        check(manifest(folder) == manifest(reference) and "summary.json" in manifest(folder),
              "SIGTERM: the resumed run lists the uninterrupted run's files")
        check(run(["resume", folder], folder + ".again.log") == 0, "resume of a finished run exits 0")

        # A folder carried elsewhere with only the resume files (as git
        # carries one: no empty snapshots/ or vtk/) resumes to the same end;
        # it used to fail at its first snapshot, here the run's last.
        source = os.path.join(work, "carried_source")
        stop_at(["shear"] + SETTINGS + ["-o", source], source, total_rows // 2, source + ".log", signal.SIGTERM)
        folder = os.path.join(work, "carried")
        os.makedirs(folder)
        for name in ["config.ini", "checkpoint.h5", "timeseries.csv.partial"]:
            shutil.copy(os.path.join(source, name), folder)
        code = run(["resume", folder], folder + ".resume.log")
        check(code == 0, f"carried folder: resume exits 0 (got {code})")
        check(os.path.exists(os.path.join(folder, "summary.json")) and summary(reference) == summary(folder),
              "carried folder: summary.json equals the uninterrupted run's")
        if os.path.exists(os.path.join(folder, "snapshots")):
            check(same_hdf5(last_snapshot(reference), last_snapshot(folder)), "carried folder: last snapshot equal")
        else:
            check(False, "carried folder: snapshots/ made again")

        # Bad resumes: no folder, a corrupt checkpoint, a changed config.
        check(run(["resume", os.path.join(work, "missing")], os.path.join(work, "missing.log")) == 2,
              "resume of a missing folder exits 2")
        folder = os.path.join(work, "corrupt")
        stop_at(["shear"] + SETTINGS + ["-o", folder], folder, total_rows // 2, folder + ".kill.log")
        checkpoint = os.path.join(folder, "checkpoint.h5")
        if os.path.exists(checkpoint):
            pristine = open(checkpoint, "rb").read()
            rng = random.Random(11)
            cuts = [0, 7, 100] + sorted(rng.randrange(100, len(pristine)) for _ in range(6)) + [len(pristine) - 1]
            for cut in cuts:
                with open(checkpoint, "wb") as f:
                    f.write(pristine[:cut])
                code = run(["resume", folder], folder + ".log")
                lines = open(folder + ".log").read().strip().splitlines()
                check(code == 2 and len(lines) == 1 and "checkpoint" in lines[0],
                      f"truncated checkpoint ({cut} bytes): exit {code}, {lines}")
            # A flipped byte is refused (exit 2, one line), unless it lies
            # where nothing is read: then the resumed run must be exact.
            for offset in sorted(rng.randrange(len(pristine)) for _ in range(6)):
                damaged = bytearray(pristine)
                damaged[offset] ^= 0x40
                with open(checkpoint, "wb") as f:
                    f.write(damaged)
                trial = folder + f"-flip{offset}"
                shutil.copytree(folder, trial)
                code = run(["resume", trial], trial + ".log")
                lines = open(trial + ".log").read().strip().splitlines()
                if code == 0:
                    compare(reference, trial, f"flip at {offset} (accepted)")
                else:
                    check(code == 2 and len(lines) == 1, f"flip at {offset}: exit {code}, {lines}")
                print(f"flip at byte {offset}: exit {code}")
            # A checkpoint of another format (an older rollcd's): named as
            # such, with the format it has and the one this rollcd reads.
            for part, offset in (("world", 8), ("run", 8)):
                with open(checkpoint, "wb") as f:
                    f.write(pristine)
                with h5py.File(checkpoint, "r+") as f:
                    image = bytearray(f[part][()])
                    image[offset:offset + 8] = (1).to_bytes(8, "little")
                    chunks = f[part].chunks
                    del f[part]
                    f.create_dataset(part, data=image, chunks=chunks, fletcher32=True)
                code = run(["resume", folder], folder + ".log")
                lines = open(folder + ".log").read().strip().splitlines()
                check(code == 2 and len(lines) == 1 and "written by another rollcd" in lines[0]
                      and ("world state format 1," if part == "world" else "run state format 1;") in lines[0],
                      f"{part} state of another format: exit {code}, {lines}")
            with open(checkpoint, "wb") as f:
                f.write(pristine)
            with open(os.path.join(folder, "config.ini"), "a") as f:
                f.write("\n")
            code = run(["resume", folder], folder + ".log")
            check(code == 2 and "another config.ini" in open(folder + ".log").read(),
                  f"changed config.ini: exit {code}")
        else:
            check(False, "corrupt case: the killed run left a checkpoint")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("test_cli_resume:", "FAILED" if failures else "passed", f"({len(failures)} failures)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
