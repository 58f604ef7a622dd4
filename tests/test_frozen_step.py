#!/usr/bin/python3
"""rollcd_frozen_step (bench/variants/frozen_step.c) and its reader
bench/variants/frozen_summarise.py.

A tiny shear run leaves a checkpoint; from it the program steps copies of
two states with two variants at two tolerances. It must write one row per
state, variant and tolerance, the same file twice over (the engine is
deterministic), the same rows for one variant whether or not the other
variant's copies are stepped too (the copies never steer the trajectory),
and the tighter
tolerance must not end a step further from a solution (its residual no
larger). The reader is checked on a synthetic file whose differences are
known. Bad input: status 2 and one line, nothing left behind. Run by ctest;
standard library only.
"""
import csv
import os
import subprocess
import sys
import tempfile

from checks import check, failures

BIN = os.environ.get("ROLLCD_BIN")
FROZEN = os.environ.get("ROLLCD_FROZEN_STEP_BIN")
SOURCE = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SUMMARISE = os.path.join(SOURCE, "bench", "variants", "frozen_summarise.py")
TINY = ["--set", "sample.n_particles=40", "--set", "sample.settle_max_steps=300", "--set", "shear.strain=0.01",
        "--set", "output.sample_strain=0.005", "--set", "shear.inertial_number=0.01",
        "--set", "output.checkpoint_strain=0.004"]


def rows_of(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def refused(args, what):
    r = subprocess.run(args, capture_output=True, text=True)
    lines = r.stderr.splitlines()
    check(r.returncode == 2 and len(lines) == 1, f"{what}: status {r.returncode}, stderr {lines}")


def test_program(work):
    run = os.path.join(work, "run")
    r = subprocess.run([BIN, "shear", *TINY, "-o", run], capture_output=True, text=True, timeout=300)
    checkpoint = os.path.join(run, "checkpoint.h5")
    if not check(r.returncode == 0 and os.path.exists(checkpoint), f"tiny run: {r.returncode} {r.stderr}"):
        return None
    outputs = []
    for k in range(2):
        out = os.path.join(work, f"frozen{k}.csv")
        r = subprocess.run([FROZEN, checkpoint, out, "--states", "2", "--interval", "3", "--tolerances",
                            "1e-3,1e-7", "--max-sweeps", "20000"], capture_output=True, text=True, timeout=300)
        check(r.returncode == 0, f"frozen step: status {r.returncode}, {r.stderr}")
        outputs.append(out)
    if failures:
        return None
    with open(outputs[0]) as a, open(outputs[1]) as b:
        check(a.read() == b.read(), "two runs from one checkpoint wrote different files")
    rows = rows_of(outputs[0])
    alone = os.path.join(work, "alone.csv")
    r = subprocess.run([FROZEN, checkpoint, alone, "--states", "2", "--interval", "3", "--tolerances", "1e-3,1e-7",
                        "--max-sweeps", "20000", "--variants", "accelerated"], capture_output=True, text=True,
                       timeout=300)
    check(r.returncode == 0, f"one variant: status {r.returncode}, {r.stderr}")
    if r.returncode == 0:
        check(rows_of(alone) == [row for row in rows if row["variant"] == "accelerated"],
              "the accelerated variant's rows change when the other variant's copies are stepped as well")
    keys = {(r["state"], r["variant"], float(r["tolerance"])) for r in rows}
    check(len(rows) == 8 and len(keys) == 8, f"{len(rows)} rows, {len(keys)} distinct: expected 2 x 2 x 2")
    for state in ("0", "1"):
        for variant in ("accelerated", "coloured-accelerated"):
            loose = next(r for r in rows if (r["state"], r["variant"], float(r["tolerance"])) == (state, variant, 1e-3))
            tight = next(r for r in rows if (r["state"], r["variant"], float(r["tolerance"])) == (state, variant, 1e-7))
            check(float(tight["residual"]) <= float(loose["residual"]),
                  f"state {state}, {variant}: residual {tight['residual']} at 1e-7 above {loose['residual']} at 1e-3")
            check(int(tight["sweeps"]) >= int(loose["sweeps"]), f"state {state}, {variant}: fewer sweeps at 1e-7")
    # Bad input.
    missing = os.path.join(work, "nothing.h5")
    left = os.path.join(work, "left.csv")
    refused([FROZEN, missing, left], "missing checkpoint")
    refused([FROZEN, checkpoint, left, "--tolerances", "1e-4,x"], "bad tolerance")
    refused([FROZEN, checkpoint, left, "--variants", "colored"], "unknown variant")
    refused([FROZEN, checkpoint, left, "--states"], "missing value")
    refused([FROZEN, checkpoint, left, "--states", "1e10"], "too many states")
    refused([FROZEN, checkpoint, left, "--interval", "2.5"], "fractional interval")
    refused([FROZEN, checkpoint, left, "--max-sweeps", "0"], "no sweeps")
    refused([FROZEN, checkpoint, left, "--trajectory-variant", "fast"], "unknown trajectory variant")
    refused([FROZEN, checkpoint, left, "--trajectory-tolerance", "-1"], "negative trajectory tolerance")
    refused([FROZEN, checkpoint, os.path.join(work, "no", "such", "folder.csv")], "unwritable output")
    check(not os.path.exists(left), "a refused run left its output file")
    return outputs[0]


def test_summarise(work, real_csv):
    # Two states; the coloured variant's mu* is 0.01 below the accelerated
    # one's at the loose tolerance and equal at the tight one, the accelerated
    # one's loose mu* 0.02 and 0.04 above its tight one: differences
    # +0.03 +- 0.01 and -0.01.
    path = os.path.join(work, "synthetic.csv")
    header = ("state,time,variant,tolerance,sweeps,converged,residual,mu_star,wall_ratio,anisotropy,"
              "coordination,sliding_fraction,rolling_fraction,solid_fraction,max_overlap\n")
    with open(path, "w") as f:
        f.write("# synthetic\n" + header)
        for state, base in ((0, 0.40), (1, 0.50)):
            shift = 0.02 if state == 0 else 0.04
            for variant, loose in (("accelerated", base + shift), ("coloured-accelerated", base + shift - 0.01)):
                f.write(f"{state},1,{variant},1e-4,100,1,1e-5,{loose},0.5,0.4,1.6,0.3,0.5,0.8,1e-5\n")
                f.write(f"{state},1,{variant},1e-8,9000,1,1e-9,{base},0.5,0.4,1.6,0.3,0.5,0.8,1e-5\n")
    r = subprocess.run([sys.executable, SUMMARISE, path], capture_output=True, text=True)
    check(r.returncode == 0, f"summarise: status {r.returncode}, {r.stderr}")
    lines = r.stdout.splitlines()
    accelerated_line = next((l for l in lines if l.startswith("accelerated") and "1.0e-04:" in l and "mu_star" in l),
                            "")
    check("mu_star +0.03000 +- 0.01000" in accelerated_line, f"accelerated against its reference: {accelerated_line}")
    coloured_line = next((l for l in lines if l.startswith("coloured-accelerated") and "mu_star" in l), "")
    check("mu_star +0.02000 +- 0.01000" in coloured_line, f"coloured against its reference: {coloured_line}")
    between = next((l for l in lines if l.startswith(" 1.0e-04:")), "")
    check("mu_star -0.01000 +- 0.00000" in between, f"between the variants at 1e-4: {between}")
    if real_csv:
        r = subprocess.run([sys.executable, SUMMARISE, real_csv], capture_output=True, text=True)
        check(r.returncode == 0 and "2 states" in r.stdout, f"summarise on the program's file: {r.stdout} {r.stderr}")
    refused([sys.executable, SUMMARISE, os.path.join(work, "absent.csv")], "summarise: missing file")
    empty = os.path.join(work, "empty.csv")
    with open(empty, "w") as f:
        f.write(header)
    refused([sys.executable, SUMMARISE, empty], "summarise: no rows")
    other = os.path.join(work, "other.csv")
    with open(path) as f, open(other, "w") as g:
        g.write("".join(line for line in f if ",1e-8," not in line))
    refused([sys.executable, SUMMARISE, path, other], "summarise: files of other tolerances")
    with open(other, "w") as g:
        g.write(header + "0,1,accelerated,1e-4,100,1,1e-5,0.4,0.5,0.4,1.6,0.3,0.5,0.8,1e-5\n"
                "0,1,accelerated,1e-8,9000,1,1e-9,0.4,0.5,0.4,1.6,0.3,0.5,0.8,1e-5\n"
                "1,1,accelerated,1e-4,100,1,1e-5,0.4,0.5,0.4,1.6,0.3,0.5,0.8,1e-5\n")
    refused([sys.executable, SUMMARISE, other], "summarise: a state without its reference")


def main():
    if not BIN or not FROZEN:
        print("test_frozen_step: ROLLCD_BIN and ROLLCD_FROZEN_STEP_BIN must be set (ctest sets them)",
              file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory(prefix="rollcd-frozen-") as work:
        real = test_program(work)
        test_summarise(work, real)
    print(f"test_frozen_step: {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
