"""Study files cut at many points and with bytes flipped: rollcd sweep
--emit-slurm (which reads and checks the whole study without running a case)
never crashes: it accepts the file (exit 0, when the cut still leaves a valid
study) or refuses it with one line naming the file (exit 2)."""
import os
import random
import shutil
import subprocess
import sys
import tempfile

BIN = os.environ["ROLLCD_BIN"]
SOURCE = os.environ["ROLLCD_SOURCE_DIR"]
failures = []


def main():
    text = open(os.path.join(SOURCE, "examples", "study_tiny.ini"), "rb").read()
    work = tempfile.mkdtemp(prefix="rollcd-study-cut-")
    rng = random.Random(3)
    trials = [("cut", cut, text[:cut]) for cut in range(0, len(text), max(1, len(text) // 60))]
    for _ in range(40):
        damaged = bytearray(text)
        offset = rng.randrange(len(text))
        damaged[offset] = rng.randrange(256)
        trials.append(("flip", offset, bytes(damaged)))
    counts = {0: 0, 2: 0}
    try:
        for kind, where, content in trials:
            path = os.path.join(work, "study.ini")
            with open(path, "wb") as f:
                f.write(content)
            out = os.path.join(work, "out")
            p = subprocess.run([BIN, "sweep", path, "--emit-slurm", "-o", out], capture_output=True, timeout=60)
            lines = p.stderr.decode(errors="replace").strip().splitlines()
            ok = p.returncode == 0 or (p.returncode == 2 and len(lines) == 1 and "study.ini" in lines[0])
            if not ok:
                failures.append(f"{kind} at {where}: exit {p.returncode}, {lines[:3]}")
                print("FAIL:", failures[-1])
            if p.returncode == 2 and os.path.exists(out):
                failures.append(f"{kind} at {where}: refused but {out} was created")
            counts[p.returncode] = counts.get(p.returncode, 0) + 1
            shutil.rmtree(out, ignore_errors=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"test_sweep_truncated: {len(trials)} files, accepted {counts.get(0, 0)}, refused {counts.get(2, 0)}, "
          f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
