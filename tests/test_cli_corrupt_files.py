#!/usr/bin/env python3
"""Damaged run folders, as rollcd analyze meets them. A tiny shear run
provides real files; then its snapshot is truncated at many cut points and
has bytes flipped at many offsets, its config.ini likewise, and the
snapshots folder is replaced by things that are not snapshots. Every run of
rollcd analyze must end with exit status 0 or 2, never a crash or a
sanitizer report: 2 with one line on stderr naming the file, and no
analysis.json; 0 only where the damage fell on bytes that are never read,
with exactly the undamaged folder's results. Run by ctest (ROLLCD_BIN);
tests/test_io_snapshot.c does the same on the library's reader directly.
"""
import os
import random
import shutil
import subprocess
import sys
import tempfile

BIN = os.environ.get("ROLLCD_BIN")
TINY_RUN = ["--set", "sample.n_particles=40", "--set", "sample.settle_max_steps=300", "--set",
            "shear.strain=0.004", "--set", "shear.inertial_number=0.01", "--set", "output.sample_strain=0.002",
            "--set", "output.snapshot_strain=0.002"]
SANITIZER_WORDS = ("AddressSanitizer", "LeakSanitizer", "runtime error:", "UndefinedBehaviorSanitizer")


class Tally:
    def __init__(self, name):
        self.name, self.rejected, self.identical, self.failures = name, 0, 0, []

    def line(self):
        return "%s: %d rejected, %d unchanged, %d wrong" % (self.name, self.rejected, self.identical,
                                                            len(self.failures))


# LeakSanitizer, in sanitizer builds: HDF5 1.10 leaks one object header on
# every metadata checksum failure (HDFGroup/hdf5#3790, fixed in 1.14.5),
# which these tests provoke on purpose. Only allocations made inside libhdf5
# are let go (as in tests/test_io_snapshot.c); rollcd's own stay checked.
ENVIRONMENT = dict(os.environ)


def analyze(folder):
    r = subprocess.run([BIN, "analyze", folder], capture_output=True, timeout=120, env=ENVIRONMENT)
    return r.returncode, r.stderr.decode("utf-8", "replace")


def make_folder(root, name, config, snapshot):
    """A run folder holding config (bytes) and one snapshot (bytes)."""
    folder = os.path.join(root, name)
    os.makedirs(os.path.join(folder, "snapshots"))
    with open(os.path.join(folder, "config.ini"), "wb") as f:
        f.write(config)
    if snapshot is not None:
        with open(os.path.join(folder, "snapshots", "snapshot_00000.h5"), "wb") as f:
            f.write(snapshot)
    return folder


def check(tally, folder, reference, what, damaged_file, allow_same=True):
    status, err = analyze(folder)
    result = os.path.join(folder, "analysis.json")
    problems = []
    if any(word in err for word in SANITIZER_WORDS):
        problems.append("sanitizer report")
    if status == 2:
        tally.rejected += 1
        if err.count("\n") != 1 or not err.startswith("rollcd analyze: "):
            problems.append("not one line")
        if damaged_file not in err:
            problems.append("does not name %s" % damaged_file)
        if os.path.exists(result):
            problems.append("wrote analysis.json")
    elif status == 0 and allow_same:
        with open(result, "rb") as f:
            if f.read() == reference:
                tally.identical += 1
            else:
                problems.append("accepted with different results")
    else:
        problems.append("exit status %d" % status)
    leftovers = [n for n in os.listdir(folder) if n.startswith(".")]
    if leftovers:
        problems.append("left %s" % leftovers)
    if problems:
        tally.failures.append("%s: %s; stderr: %r" % (what, ", ".join(problems), err[:300]))
    shutil.rmtree(folder)


def cut_points(size, count):
    """Both ends, the HDF5 superblock and evenly spread cuts."""
    points = {0, 1, 7, 8, 47, 48, 95, 96, 511, 512, 2047, 2048, size // 2, size - 8, size - 1}
    points.update(size * k // count for k in range(1, count))
    return sorted(p for p in points if 0 <= p < size)


def main():
    if not BIN:
        print("test_cli_corrupt_files: ROLLCD_BIN must be set (ctest sets it)", file=sys.stderr)
        return 1
    root = tempfile.mkdtemp(prefix="rollcd-corrupt-")
    tallies = []
    suppressions = os.path.join(root, "lsan.supp")
    with open(suppressions, "w") as f:
        f.write("leak:libhdf5\n")
    ENVIRONMENT["LSAN_OPTIONS"] = "suppressions=%s:print_suppressions=0" % suppressions
    try:
        run = os.path.join(root, "run")
        r = subprocess.run([BIN, "shear"] + TINY_RUN + ["-o", run], capture_output=True, timeout=300)
        if r.returncode != 0:
            print("the tiny run failed: %s" % r.stderr.decode("utf-8", "replace"))
            return 1
        names = sorted(os.listdir(os.path.join(run, "snapshots")))
        with open(os.path.join(run, "snapshots", names[-1]), "rb") as f:
            snapshot = f.read()
        with open(os.path.join(run, "config.ini"), "rb") as f:
            config = f.read()
        # The reference: the same folder, undamaged.
        folder = make_folder(root, "reference", config, snapshot)
        status, err = analyze(folder)
        if status != 0:
            print("analyze of the undamaged folder failed: %s" % err)
            return 1
        with open(os.path.join(folder, "analysis.json"), "rb") as f:
            reference = f.read()
        shutil.rmtree(folder)
        print("snapshot %s: %d bytes, config.ini %d bytes" % (names[-1], len(snapshot), len(config)))
        rng = random.Random(20080801)

        t = Tally("snapshot truncated")
        for cut in cut_points(len(snapshot), 40):
            folder = make_folder(root, "cut-%d" % cut, config, snapshot[:cut])
            check(t, folder, reference, "cut at %d" % cut, "snapshot_00000.h5", allow_same=False)
        tallies.append(t)

        t = Tally("snapshot bytes flipped")
        offsets = sorted(set([0, 1, 4, 8, 9, 10, 11, 12, 13, 44, 45, len(snapshot) - 1] +
                             [rng.randrange(2048) for _ in range(40)] +
                             [rng.randrange(len(snapshot)) for _ in range(100)]))
        for offset in offsets:
            damaged = bytearray(snapshot)
            damaged[offset] ^= 1 << rng.randrange(8) if offset % 2 else 0xFF
            folder = make_folder(root, "flip-%d" % offset, config, bytes(damaged))
            check(t, folder, reference, "flip at %d" % offset, "snapshot_00000.h5")
        tallies.append(t)
        if t.rejected < len(offsets) // 2:
            t.failures.append("only %d of %d flips rejected" % (t.rejected, len(offsets)))

        t = Tally("snapshot spans overwritten")
        for k in range(30):
            damaged = bytearray(snapshot)
            start = rng.randrange(len(snapshot))
            length = rng.choice([2, 16, 256, 4096])
            fill = rng.choice([b"\0", b"\xff", bytes([rng.randrange(256)])])
            damaged[start:start + length] = fill * len(damaged[start:start + length])
            folder = make_folder(root, "span-%d" % k, config, bytes(damaged))
            check(t, folder, reference, "span at %d+%d" % (start, length), "snapshot_00000.h5")
        tallies.append(t)

        # A damaged config.ini may still be a valid configuration (with
        # other values): then any result goes, but never a crash.
        t = Tally("config.ini truncated or flipped (unchanged: still valid)")
        for cut in cut_points(len(config), 20):
            folder = make_folder(root, "config-cut-%d" % cut, config[:cut], snapshot)
            status, err = analyze(folder)
            if status not in (0, 2) or any(word in err for word in SANITIZER_WORDS) or \
                    (status == 2 and (err.count("\n") != 1 or "config.ini" not in err)):
                t.failures.append("config cut at %d: exit %d, %r" % (cut, status, err[:300]))
            else:
                t.rejected += status == 2
                t.identical += status == 0
            shutil.rmtree(folder)
        for k in range(30):
            damaged = bytearray(config)
            damaged[rng.randrange(len(config))] = rng.choice(b"\0\n[]=;#x-.9 \xff")
            folder = make_folder(root, "config-flip-%d" % k, bytes(damaged), snapshot)
            status, err = analyze(folder)
            if status not in (0, 2) or any(word in err for word in SANITIZER_WORDS) or \
                    (status == 2 and (err.count("\n") != 1 or "config.ini" not in err)):
                t.failures.append("config flip %d: exit %d, %r" % (k, status, err[:300]))
            else:
                t.rejected += status == 2
                t.identical += status == 0
            shutil.rmtree(folder)
        tallies.append(t)

        # Things in the snapshots folder that are not snapshots.
        t = Tally("not snapshots")
        odd = [
            ("empty file", b""),
            ("text", b"not an HDF5 file\n"),
            ("config.ini renamed", config),
            ("HDF5 signature alone", b"\x89HDF\r\n\x1a\n"),
            ("random bytes", bytes(rng.randrange(256) for _ in range(20000))),
            ("two snapshots glued", snapshot + snapshot),
            ("snapshot with a tail", snapshot + b"\0" * 1000),
        ]
        for k, (what, data) in enumerate(odd):
            folder = make_folder(root, "odd-%d" % k, config, data)
            # Bytes after the end HDF5 records for its file are never read.
            check(t, folder, reference, what, "snapshot_00000.h5", allow_same=what in ("two snapshots glued",
                                                                                     "snapshot with a tail"))
        folder = make_folder(root, "odd-dir", config, None)
        os.mkdir(os.path.join(folder, "snapshots", "snapshot_00000.h5"))
        check(t, folder, reference, "a folder named like a snapshot", "snapshot_00000.h5", allow_same=False)
        folder = make_folder(root, "odd-link", config, None)
        os.symlink(os.path.join(folder, "nowhere.h5"), os.path.join(folder, "snapshots", "snapshot_00000.h5"))
        check(t, folder, reference, "a dangling link", "snapshot_00000.h5", allow_same=False)
        folder = make_folder(root, "odd-nosnap", config, None)
        check(t, folder, reference, "no snapshot", "snapshots", allow_same=False)
        folder = make_folder(root, "odd-file", config, None)
        os.rmdir(os.path.join(folder, "snapshots"))
        with open(os.path.join(folder, "snapshots"), "wb") as f:
            f.write(snapshot)
        check(t, folder, reference, "snapshots is a file", "snapshots", allow_same=False)
        folder = make_folder(root, "odd-confdir", config, snapshot)
        os.remove(os.path.join(folder, "config.ini"))
        os.mkdir(os.path.join(folder, "config.ini"))
        check(t, folder, reference, "config.ini is a folder", "config.ini", allow_same=False)
        tallies.append(t)
    finally:
        shutil.rmtree(root, ignore_errors=True)
    failures = 0
    for t in tallies:
        print(t.line())
        for f in t.failures[:20]:
            print("  " + f)
        failures += len(t.failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
