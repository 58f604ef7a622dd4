"""rollcd shear --packing FILE: a packing of the user's own instead of a
deposited one, from another run's snapshot or from text. The disks are
settled and sheared; config.ini's sample keys describe them and
summary.json names the file. Bad packings are refused before the run
folder exists: exit status 2, one line naming the file (and line or
disks), no folder.

Run by ctest (ROLLCD_BIN set); Python standard library only."""
import json
import os
import subprocess
import tempfile

from checks import check, failures

BIN = os.environ["ROLLCD_BIN"]
QUICK = ["--set", "shear.strain=0.02", "--set", "shear.inertial_number=1e-2", "--set", "output.sample_strain=0.005",
         "--quiet"]


def shear(work, *arguments):
    return subprocess.run([BIN, "shear", *arguments, *QUICK], cwd=work, capture_output=True, text=True, timeout=300)


def lattice(count, columns, box_width, extra=""):
    rows = "\n".join(f"{(k % columns) + 0.5} {0.5 + k // columns} 0.5" for k in range(count))
    return f"# a square lattice\nbox_width {box_width}\n\n{rows}\n{extra}"


with tempfile.TemporaryDirectory() as work:
    first = shear(work, "--set", "sample.n_particles=60", "-o", "first")
    check(first.returncode == 0, f"the first run: {first.stderr}")
    with open(os.path.join(work, "first", "summary.json")) as file:
        original = json.load(file)
    snapshot = os.path.join("first", "snapshots", "snapshot_00000.h5")
    again = shear(work, "--packing", snapshot, "-o", "again")
    check(again.returncode == 0, f"--packing a snapshot: {again.stderr}")
    with open(os.path.join(work, "again", "summary.json")) as file:
        summary = json.load(file)
    check(summary["n_particles"] == 60 and summary["box_width"] == original["box_width"],
          f"the snapshot's disks and box: {summary['n_particles']}, {summary['box_width']}")
    check(summary["mean_diameter"] == original["mean_diameter"], "the snapshot's diameters")
    check(summary.get("packing_file") == snapshot, f"summary.json names the file: {summary.get('packing_file')}")
    check("packing_file" not in original, "a deposited run names none")
    check("sample: the disks of " + snapshot in again.stdout, "the sample line names the file")
    with open(os.path.join(work, "again", "config.ini")) as file:
        config = file.read()
    check("n_particles = 60" in config and f"box_width = {original['box_width']!r}"[:20] in config,
          "config.ini describes the sample")

    with open(os.path.join(work, "lattice.txt"), "w") as file:
        file.write(lattice(40, 10, 10))
    text = shear(work, "--packing", "lattice.txt", "-o", "lattice")
    check(text.returncode == 0, f"--packing a text file: {text.stderr}")
    if text.returncode == 0:
        with open(os.path.join(work, "lattice", "summary.json")) as file:
            summary = json.load(file)
        check(summary["n_particles"] == 40 and summary["box_width"] == 10 and summary["mean_diameter"] == 1,
              "the text file's disks and box")

    refused = [
        ("overlap.txt", lattice(30, 10, 10, "0.9 0.5 0.5\n"), "overlap.txt: disks 0 and 30 overlap by more than"),
        ("across.txt", lattice(30, 10, 10, "9.9 0.5 0.5\n"), "across.txt: disks 0 and 30 overlap by more than"),
        ("outside.txt", lattice(30, 10, 10, "11 3 0.5\n"), "outside.txt: disk 30 at (11, 3): outside the box"),
        ("below.txt", lattice(30, 10, 10, "5 -0.2 0.5\n"), "below.txt: disk 30 at (5, -0.2): outside the box"),
        ("few.txt", lattice(19, 10, 10), "few.txt: 19 disks cannot make a sheared sample: at least 20"),
        ("narrow.txt", "box_width 3.5\n" + "\n".join(f"{(k % 3) + 0.5} {0.5 + k // 3} 0.5" for k in range(30)),
         "narrow.txt: box_width 3.5 holds fewer than 4 of its largest disks"),
        ("malformed.txt", "box_width 10\n1 2\n", "malformed.txt:2: expected three numbers 'x y radius'"),
        ("nobox.txt", "1 1 0.5\n", "nobox.txt: no 'box_width L' line"),
        ("twice.txt", "box_width 10\nbox_width 11\n", "twice.txt:2: box_width given again (first on line 1)"),
        ("radius.txt", lattice(30, 10, 10, "5 8 -1\n"), "radius.txt: disk 30: a radius that is not positive"),
        ("empty.txt", "box_width 10\n", "empty.txt: no disks"),
    ]
    for name, content, expected in refused:
        with open(os.path.join(work, name), "w") as file:
            file.write(content)
        p = shear(work, "--packing", name, "-o", "out-" + name)
        check(p.returncode == 2, f"{name}: status {p.returncode}")
        check(p.stderr.startswith("rollcd shear: --packing: " + expected) and p.stderr.count("\n") == 1,
              f"{name}: {p.stderr!r}")
        check(not os.path.exists(os.path.join(work, "out-" + name)), f"{name}: no run folder")
    for argument, expected in [("missing.txt", "missing.txt: cannot open"), (".", ".: cannot read"),
                               ("first/summary.json", "first/summary.json:1: expected three numbers")]:
        p = shear(work, "--packing", argument, "-o", "out-x")
        check(p.returncode == 2 and expected in p.stderr and not os.path.exists(os.path.join(work, "out-x")),
              f"--packing {argument}: {p.returncode} {p.stderr!r}")
    p = subprocess.run([BIN, "shear", "--packing"], capture_output=True, text=True)
    check(p.returncode == 2 and "--packing needs a value" in p.stderr, f"--packing alone: {p.stderr!r}")

print("test_cli_packing_file:", "FAIL" if failures else "ok")
raise SystemExit(1 if failures else 0)
