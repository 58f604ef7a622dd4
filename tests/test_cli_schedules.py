"""The strain schedules of rollcd shear: measurements every
output.sample_strain, snapshots every output.snapshot_strain and PDF frames
every output.pdf_strain, each at the step where the strain crosses its next
multiple, whatever the step, with no duplicate at the end. The example of
issue 37: snapshot_strain = 0.01 to gamma = 0.05 gives snapshots at 0.01,
0.02, 0.03, 0.04 and 0.05 (not 0.0499 and 0.0500, nor a missing 0.03).

Run by ctest (ROLLCD_BIN set); the snapshots' strains are read with h5dump."""
import json
import os
import shutil
import subprocess
import tempfile

from checks import check, failures

BIN = os.environ["ROLLCD_BIN"]
if not shutil.which("h5dump"):
    print("skipped: no h5dump")
    raise SystemExit(77)


def strain_of(path):
    out = subprocess.run(["h5dump", "-a", "strain", path], capture_output=True, text=True).stdout
    return float(out.split("(0):")[1].split()[0])


with tempfile.TemporaryDirectory() as work:
    folder = os.path.join(work, "run")
    p = subprocess.run([BIN, "shear", "--set", "sample.n_particles=100", "--set", "shear.inertial_number=5e-3",
                        "--set", "shear.strain=0.05", "--set", "output.snapshot_strain=0.01", "--set",
                        "output.sample_strain=0.005", "--set", "output.pdf_strain=0.004", "--quiet", "-o", folder],
                       capture_output=True, text=True, timeout=300)
    check(p.returncode == 0, f"the run: {p.stderr}")
    snapshots = sorted(os.listdir(os.path.join(folder, "snapshots")))
    strains = [strain_of(os.path.join(folder, "snapshots", name)) for name in snapshots]
    check(len(strains) == 5, f"five snapshots: {strains}")
    with open(os.path.join(folder, "timeseries.csv")) as file:
        rows = [line.split(",") for line in file.read().splitlines()[1:]]
    series = [float(row[0]) for row in rows]
    # One step's strain: the largest gap between a multiple and the first row past it bounds it.
    step = max(b - a for a, b in zip(series, series[1:])) - 0.005
    check(0 < step < 1e-3, f"a step's strain {step}")
    for k, strain in enumerate(strains):
        target = 0.01 * (k + 1)
        check(target <= strain + 1e-12 and strain < target + 1e-4, f"snapshot {k} at {strain}, target {target}")
    check(len(set(round(s, 6) for s in strains)) == len(strains), "no two snapshots at one strain")
    for k, strain in enumerate(series[:-1]):
        target = 0.005 * (k + 1)
        check(target <= strain < target + 1e-4, f"row {k} at {strain}, target {target}")
    check(series[-1] >= 0.05, f"the last row at the end: {series[-1]}")
    with open(os.path.join(folder, "summary.json")) as file:
        summary = json.load(file)
    # Steady from 0.02 (the last 60 % of 0.05): frames at 0.02, then each multiple of 0.004 crossed.
    expected = 1 + sum(1 for k in range(1, 20) if 0.02 < 0.004 * k <= series[-1] and 0.004 * k < 0.05 + 1e-4)
    check(summary["pdf_frames"] == expected, f"PDF frames {summary['pdf_frames']}, expected {expected}")

print("test_cli_schedules:", "FAIL" if failures else "ok")
raise SystemExit(1 if failures else 0)
