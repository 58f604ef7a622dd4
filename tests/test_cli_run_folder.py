#!/usr/bin/python3
"""Run folders are never silently replaced or mixed (docs/LAB.md, "The run
folder"):
- summary.json's manifest ("files") lists every file of the run, itself
  included, and nothing else;
- a second `rollcd shear -o DIR` into a finished run is refused (exit 2,
  one line, the old files untouched); with --overwrite the old run's files
  go first, so a rerun with fewer snapshots leaves none of the old ones;
- --overwrite refuses a folder that holds a file no run wrote, and removes
  nothing;
- `rollcd analyze` reads only the snapshots the manifest lists;
- an unfinished run is refused with the way to resume it;
- a folder with files but no run takes a run and keeps them.

Run by ctest (ROLLCD_BIN set); Python standard library only.
"""
import json
import os
import shutil
import subprocess
import tempfile

from checks import check, failures

BIN = os.environ["ROLLCD_BIN"]
BASE = ["--set", "sample.n_particles=20", "--set", "shear.inertial_number=1e-2", "--quiet"]


def shear(folder, *extra):
    return subprocess.run([BIN, "shear"] + BASE + list(extra) + ["-o", folder], capture_output=True, text=True,
                          timeout=300)


def files(folder):
    found = []
    for root, _, names in os.walk(folder):
        for name in names:
            found.append(os.path.relpath(os.path.join(root, name), folder))
    return sorted(found)


def manifest(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f)["files"]


with tempfile.TemporaryDirectory() as work:
    run = os.path.join(work, "run")
    p = shear(run, "--set", "shear.strain=0.06", "--set", "output.snapshot_strain=0.02")
    check(p.returncode == 0, f"first run: status {p.returncode}, {p.stderr}")
    listed = manifest(run)
    check(sorted(listed) == files(run), f"manifest: {sorted(listed)} against {files(run)}")
    snapshots = [name for name in listed if name.startswith("snapshots/")]
    check(len(snapshots) >= 3 and "summary.json" in listed, f"manifest: {len(snapshots)} snapshots")

    before = {name: os.path.getmtime(os.path.join(run, name)) for name in files(run)}
    p = shear(run, "--set", "shear.strain=0.02")
    check(p.returncode == 2, f"rerun: refused with status 2, got {p.returncode}")
    check(len(p.stderr.strip().splitlines()) == 1 and "holds a finished run" in p.stderr and "--overwrite" in p.stderr,
          f"rerun: one line naming --overwrite: {p.stderr!r}")
    check(before == {name: os.path.getmtime(os.path.join(run, name)) for name in files(run)},
          "rerun: the old run untouched")

    p = subprocess.run([BIN, "analyze", run], capture_output=True, text=True, timeout=300)
    check(p.returncode == 0, f"analyze: {p.stderr}")
    p = shear(run, "--set", "shear.strain=0.02", "--overwrite")
    check(p.returncode == 0, f"--overwrite: status {p.returncode}, {p.stderr}")
    now = [name for name in files(run) if name.startswith("snapshots/")]
    check(len(now) == 1, f"--overwrite: no stale snapshot left: {now}")
    check(not os.path.exists(os.path.join(run, "analysis.json")), "--overwrite: the old analysis.json went too")
    check(sorted(manifest(run)) == files(run), "--overwrite: the new manifest lists the folder")

    # A snapshot that is not the run's is no part of it.
    shutil.copy(os.path.join(run, now[0]), os.path.join(run, "snapshots", "snapshot_00099.h5"))
    p = subprocess.run([BIN, "analyze", run], capture_output=True, text=True, timeout=300)
    check(p.returncode == 0 and p.stdout.startswith("1 snapshots"), f"analyze reads the manifest's: {p.stdout!r}")
    p = shear(run, "--set", "shear.strain=0.02", "--overwrite")
    check(p.returncode == 2 and "snapshot_00099.h5" in p.stderr and "nothing was removed" in p.stderr,
          f"--overwrite with a stranger's file: status {p.returncode}, {p.stderr!r}")
    check(os.path.exists(os.path.join(run, "summary.json")), "--overwrite refused: nothing removed")
    os.remove(os.path.join(run, "snapshots", "snapshot_00099.h5"))
    with open(os.path.join(run, "notes.txt"), "w") as f:
        f.write("mine\n")
    p = shear(run, "--set", "shear.strain=0.02", "--overwrite")
    check(p.returncode == 2 and "notes.txt" in p.stderr, f"--overwrite with a user's notes: {p.stderr!r}")
    check(open(os.path.join(run, "notes.txt")).read() == "mine\n", "the user's notes kept")

    os.remove(os.path.join(run, "notes.txt"))

    # A writer's leftover temporary (a process killed while writing) goes
    # with the run; a folder inside a run's folder is refused, nothing removed.
    leftover = os.path.join(run, ".particles.pvd.tmp.host.12345")
    open(leftover, "w").close()
    os.makedirs(os.path.join(run, "snapshots", "old"))
    p = shear(run, "--set", "shear.strain=0.02", "--overwrite")
    check(p.returncode == 2 and "snapshots/old/" in p.stderr and os.path.exists(leftover),
          f"a folder inside: refused, nothing removed: {p.returncode}, {p.stderr!r}")
    os.rmdir(os.path.join(run, "snapshots", "old"))
    p = shear(run, "--set", "shear.strain=0.02", "--overwrite")
    check(p.returncode == 0 and not os.path.exists(leftover), f"a leftover temporary goes: {p.stderr!r}")

    # A folder of the user's figures is no run: a run goes beside them.
    paper = os.path.join(work, "paper")
    os.makedirs(os.path.join(paper, "figures"))
    open(os.path.join(paper, "figures", "fig1.png"), "w").close()
    p = shear(paper, "--set", "shear.strain=0.02", "--overwrite")
    check(p.returncode == 0 and os.path.exists(os.path.join(paper, "figures", "fig1.png")),
          f"a user's figure kept: {p.returncode}, {p.stderr!r}")
    check("figures/fig1.png" not in manifest(paper), "a user's figure is not the run's")

    # An unfinished run: refused, with the way to go on.
    unfinished = os.path.join(work, "unfinished")
    p = shear(run.replace("run", "unfinished"), "--set", "shear.strain=0.02")
    os.remove(os.path.join(unfinished, "summary.json"))
    p = shear(unfinished, "--set", "shear.strain=0.02")
    check(p.returncode == 2 and "unfinished run" in p.stderr and "rollcd resume" in p.stderr,
          f"unfinished: {p.returncode}, {p.stderr!r}")

    # A folder of the user's files with no run in it takes a run beside them.
    mine = os.path.join(work, "mine")
    os.makedirs(mine)
    with open(os.path.join(mine, "plan.txt"), "w") as f:
        f.write("plan\n")
    p = shear(mine, "--set", "shear.strain=0.02")
    check(p.returncode == 0 and os.path.exists(os.path.join(mine, "plan.txt")), f"a user's folder: {p.stderr}")
    check("plan.txt" not in manifest(mine), "a user's file is not the run's")

print("test_cli_run_folder:", "FAIL" if failures else "ok")
raise SystemExit(1 if failures else 0)
