#!/usr/bin/python3
"""bench/cachegrind/per_update.py on a synthetic cachegrind output whose
counts per update are known: two workloads of 10 contacts x 2 sweeps x 1
step and 5 x 2 x 3, so 50 updates; sweep_rows has 200 instructions, 4 D1
read misses and 2 mispredicted branches (lines with the trailing zeros left
out, as cachegrind writes them), the rest of the solve 50 instructions, and
a third function that must not count. A missing function, a CSV of two
scenes and a file that is no cachegrind output are refused with status 2.
Run by ctest; standard library only."""
import os
import subprocess
import sys
import tempfile

from checks import check, failures

SOURCE = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SCRIPT = os.path.join(SOURCE, "bench", "cachegrind", "per_update.py")

CACHEGRIND = """desc: I1 cache:         32768 B, 64 B, 8-way associative
cmd: rollcd_bench --scene packing_1k
events: Ir I1mr ILmr Dr D1mr DLmr Dw D1mw DLmw Bc Bcm Bi Bim
fl=src/engine/contact_solver_accelerated.c
fn=sweep_rows
10 100 0 0 20 2 1 5 0 0 10 1
11 100 0 0 20 2 1 5 0 0 10 1
fn=rcdContacts_SolveAccelerated
5 50 0 0 10 3 3 2
fn=rcdContacts_Solve
7 1000 0 0 500 50 50 10 0 0 40 20
summary: 1250 0 0 550 57 55 22 0 0 60 22 0 0
"""
HEADER = ("scene,workload,solver,threads,disks,contacts,repeat,steps,sweeps_per_step,updates_per_s_median\n")


def run(*args):
    p = subprocess.run([sys.executable, SCRIPT] + list(args), capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr.strip()


with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "cg.out")
    with open(out, "w") as f:
        f.write(CACHEGRIND)
    bench = os.path.join(tmp, "bench.csv")
    with open(bench, "w") as f:
        f.write("# machine: test\n" + HEADER + "packing_1k,cold,accelerated,0,1000,10,1,1,2.00,1e7\n"
                "packing_1k,shear,accelerated,0,1000,5,1,3,2.00,1e7\n")
    code, stdout, stderr = run(out, bench)
    print(stdout, stderr)
    check(code == 0, f"status 0 (got {code}: {stderr})")
    lines = stdout.splitlines()
    check(lines[0] == "packing_1k: 50 updates; per update:", f"the update count: {lines[0]!r}")
    check(lines[1] == "function,Ir,Dr,Dw,D1mr,D1mw,DLmr,DLmw,Bc,Bcm", "the header")
    check(lines[2] == "sweep_rows,4.00,0.80,0.20,0.08,0.00,0.04,0.00,0.40,0.04", f"the sweep: {lines[2]!r}")
    check(lines[3] == "rcdContacts_SolveAccelerated,1.00,0.20,0.04,0.06,0.00,0.06,0.00,0.00,0.00",
          f"the rest of the solve: {lines[3]!r}")
    check(lines[4] == "sum,5.00,1.00,0.24,0.14,0.00,0.10,0.00,0.40,0.04", f"the sum, without the third: {lines[4]!r}")

    code, _, stderr = run(out, bench, "sweep_rows", "no_such_function")
    check(code == 2 and "no function 'no_such_function'" in stderr, f"missing function refused: {code} {stderr}")

    two = os.path.join(tmp, "two.csv")
    with open(two, "w") as f:
        f.write(HEADER + "packing_1k,cold,accelerated,0,1000,10,1,1,2.00,1e7\n"
                "packing_10k,cold,accelerated,0,10000,10,1,1,2.00,1e7\n")
    code, _, stderr = run(out, two)
    check(code == 2 and "one scene" in stderr, f"two scenes refused: {code} {stderr}")

    code, _, stderr = run(bench, bench)
    check(code == 2 and "not a cachegrind output" in stderr, f"not a cachegrind output refused: {code} {stderr}")

if failures:
    sys.exit(1)
print("per_update.py: all checks passed")
