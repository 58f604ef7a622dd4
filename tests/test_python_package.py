"""The Python package (python/rollcd) against the built shared library:
- its structures laid out as the C compiler lays out the headers' (a small
  C program prints every size and offset);
- version and revision the command's;
- configurations: defaults, files, overrides, and the C side's one-line
  errors as RollcdError;
- a shear test whose every time-series row, formatted as timeseries.csv
  formats it, is the command's row for the same configuration, and whose
  summary is summary.json's numbers;
- bodies and contacts as record arrays in balance; a run folder read back;
- a callback's exception stopping the run; run_case and study; the example.
Needs ROLLCD_LIBRARY (set by CMake to the built librollcd.so.0), numpy and h5py."""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

library = os.environ.get("ROLLCD_LIBRARY")
if not library or not os.path.exists(library):
    print("skipped: no ROLLCD_LIBRARY (a sanitizer or fuzz build, or ROLLCD_LIBRARY=OFF)")
    sys.exit(77)
source = os.path.abspath(os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..")))
command = os.environ["ROLLCD_BIN"]
sys.path.insert(0, os.path.join(source, "python"))
import numpy  # noqa: E402

import rollcd  # noqa: E402
from rollcd import _library  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, failures  # noqa: E402


work = tempfile.mkdtemp(prefix="rollcd_python_")

# Layouts: the C compiler's sizes and offsets against ctypes'.
structures = {"rcdWorldDef": _library.WorldDef, "rcdPackingDef": _library.PackingDef,
              "rcdShearDef": _library.ShearDef, "rcdShearLabDef": _library.ShearLabDef,
              "rcdConfig": _library.Config, "rcdStudyConfig": _library.StudyConfig,
              "rcdStudyList": _library.StudyList, "rcdPackingReport": _library.PackingReport,
              "rcdStepStats": _library.StepStats, "rcdCounters": _library.Counters,
              "rcdWallState": _library.WallState, "rcdDiskDef": _library.DiskDef,
              "rcdDiskState": _library.DiskState, "rcdContactData": _library.ContactData,
              "rcdShearState": _library.ShearState, "rcdSeriesColumn": _library.SeriesColumn,
              "rcdSummaryValue": _library.SummaryValue}
lines = ['#include <stddef.h>', '#include <stdio.h>', '#include "rollcd/all.h"', "int main(void) {"]
for c_name, structure in structures.items():
    lines.append(f'    printf("{c_name} %zu\\n", sizeof({c_name}));')
    for field, _ in structure._fields_:
        lines.append(f'    printf("{c_name}.{field} %zu\\n", offsetof({c_name}, {field}));')
lines += ['    printf("RCD_SERIES_COLUMN_COUNT %d\\n", RCD_SERIES_COLUMN_COUNT);',
          '    printf("RCD_SUMMARY_VALUE_CAPACITY %d\\n", RCD_SUMMARY_VALUE_CAPACITY);',
          '    printf("RCD_CONFIG_KEY_CAPACITY %d\\n", RCD_CONFIG_KEY_CAPACITY);',
          '    printf("RCD_STUDY_LIST_CAPACITY %d\\n", RCD_STUDY_LIST_CAPACITY);', "    return 0;", "}"]
with open(os.path.join(work, "layout.c"), "w") as file:
    file.write("\n".join(lines) + "\n")
compiled = subprocess.run(["cc", "-std=c17", "-I", os.path.join(source, "include"), os.path.join(work, "layout.c"),
                           "-o", os.path.join(work, "layout")], capture_output=True, text=True)
check(compiled.returncode == 0, f"the layout program compiles: {compiled.stderr[:500]}")
if compiled.returncode == 0:
    layout = dict(line.rsplit(" ", 1) for line in
                  subprocess.run([os.path.join(work, "layout")], capture_output=True, text=True).stdout.splitlines())
    for c_name, structure in structures.items():
        check(int(layout[c_name]) == __import__("ctypes").sizeof(structure), f"sizeof({c_name})")
        for field, _ in structure._fields_:
            check(int(layout[f"{c_name}.{field}"]) == getattr(structure, field).offset, f"offsetof({c_name}, {field})")
    check(int(layout["RCD_SERIES_COLUMN_COUNT"]) == _library.SERIES_COLUMN_COUNT, "RCD_SERIES_COLUMN_COUNT")
    check(int(layout["RCD_SUMMARY_VALUE_CAPACITY"]) == _library.SUMMARY_VALUE_CAPACITY, "RCD_SUMMARY_VALUE_CAPACITY")
    check(int(layout["RCD_CONFIG_KEY_CAPACITY"]) == _library.CONFIG_KEY_CAPACITY, "RCD_CONFIG_KEY_CAPACITY")
    check(int(layout["RCD_STUDY_LIST_CAPACITY"]) == _library.STUDY_LIST_CAPACITY, "RCD_STUDY_LIST_CAPACITY")
check(rollcd.DISK_DTYPE.itemsize == 72 and rollcd.DISK_DTYPE.names[0] == "x", "DISK_DTYPE")

# Version: the command's.
version = subprocess.run([command, "--version"], capture_output=True, text=True).stdout.split()
check(version[1] == rollcd.__version__, f"rollcd.__version__ {rollcd.__version__} is the command's {version[1]}")
check(version[2] == f"({rollcd.source_revision})", "the revision is the command's")

# Configurations.
defaults = rollcd.Config()
check(defaults.c.world.time_step > 0 and defaults.c.packing.disk_count > 0, "the defaults are filled in")
quick = rollcd.Config(os.path.join(source, "examples", "quick.ini"))
check(quick.c.packing.disk_count == 300 and quick.c.world.mu_s == 0.4 and quick.c.shear.inertial_number == 5e-3,
      "examples/quick.ini read")
check("n_particles = 300" in quick.text() and quick.text().startswith("#"), "Config.text() is config.ini's text")
try:
    rollcd.Config(set={"material.mu_q": 1})
    check(False, "an unknown key is refused")
except rollcd.RollcdError as error:
    check("material.mu_q" in str(error) and error.status == "invalid argument" and "\n" not in str(error),
          f"an unknown key: one line naming it ({error})")
bad = os.path.join(work, "bad.ini")
with open(bad, "w") as file:
    file.write("[material]\nmu_s = 0.4\nmu_r = -1\n")
try:
    rollcd.Config(bad)
    check(False, "a negative mu_r is refused")
except rollcd.RollcdError as error:
    check(f"{bad}:3" in str(error) and "mu_r" in str(error), f"a bad value: file, line and key ({error})")
try:
    rollcd.Config(os.path.join(work, "missing.ini"))
    check(False, "a missing file is refused")
except rollcd.RollcdError as error:
    check("missing.ini" in str(error), f"a missing file named ({error})")

# One small test through the command and through Python.
overrides = {"sample.n_particles": 100, "sample.seed": 4, "shear.strain": 0.06, "output.sample_strain": 0.005,
             "output.pdf_strain": 0.01}
config = rollcd.Config(os.path.join(source, "examples", "quick.ini"), set=overrides)
folder = os.path.join(work, "run")
arguments = [command, "shear", os.path.join(source, "examples", "quick.ini"), "-o", folder, "--quiet"]
for key, value in overrides.items():
    arguments += ["--set", f"{key}={value}"]
ran = subprocess.run(arguments, capture_output=True, text=True)
check(ran.returncode == 0, f"rollcd shear: {ran.stderr}")
rows = []
test = rollcd.ShearTest(config)
check(test.packing["disk_count"] == 100 and test.packing["settled"], "the packing report")
summary = test.run(on_sample=rows.append)
check(len(rows) >= 12 and list(rows[0]) == list(rollcd.SERIES_COLUMNS), "a row a measurement, with every column")
formats = [_library.lib.rcdShearSeries_Column(k).contents.format.decode() for k in range(len(rollcd.SERIES_COLUMNS))]
with open(os.path.join(folder, "timeseries.csv")) as file:
    csv_lines = file.read().splitlines()
check(csv_lines[0] == ",".join(rollcd.SERIES_COLUMNS), "the columns are timeseries.csv's header")
python_lines = [",".join(f % row[name] for f, name in zip(formats, rollcd.SERIES_COLUMNS)) for row in rows]
print(f"{len(python_lines)} rows compared, the first: {python_lines[0]}")
check(python_lines == csv_lines[1:], f"every row is the command's ({len(python_lines)} and {len(csv_lines) - 1} rows)")
check(numpy.array_equal(test.series["mu_star"], numpy.array([r["mu_star"] for r in rows])), "series holds the rows")
with open(os.path.join(folder, "summary.json")) as file:
    written = json.load(file)
compared = 0
for key, value in written.items():
    if key.endswith("_time_s") or key in ("files", "units", "rollcd_version"):
        continue
    check(key in summary, f"summary has {key}")
    mine = summary.get(key)
    if isinstance(value, float) and isinstance(mine, float):
        check(math.isclose(mine, value, rel_tol=1e-15, abs_tol=1e-300), f"summary {key}: {mine} and {value}")
    else:
        check(mine == value, f"summary {key}: {mine!r} and {value!r}")
    compared += 1
check(compared > 60, f"{compared} summary values compared")

# Bodies and contacts: record arrays the library filled, in balance.
disks, contacts = test.world.disks(), test.world.contacts()
check(disks.dtype == rollcd.DISK_DTYPE and disks.shape == (100,) and disks.flags.owndata, "disks: 100 records")
check(numpy.all(disks["radius"] > 0) and numpy.all(disks["mass"] > 0), "disks: radii and masses")
check(len(contacts) > 50 and contacts.dtype == rollcd.CONTACT_DTYPE, "contacts: records")
check(numpy.allclose(numpy.hypot(contacts["normal_x"], contacts["normal_y"]), 1.0), "contacts: unit normals")
check(set(numpy.unique(contacts["body_i"][contacts["body_i"] < 0])) <= {rollcd.BOTTOM_WALL}, "bottom wall is body i")
walls = test.world.walls()
check(walls["top_force_y"] > 0, "the disks push the top wall up")
again = numpy.empty(100, dtype=rollcd.DISK_DTYPE)
check(test.world.disks(out=again) is again and numpy.array_equal(again, disks), "disks(out=) fills the caller's array")
try:
    test.run()
    check(False, "a second run is refused")
except rollcd.RollcdError as error:
    check(error.status == "state" or "state" in str(error), f"a second run: {error}")
test.close()

# A packing stepped from Python.
world, report = rollcd.build_packing(rollcd.Config(set={"sample.n_particles": 60}))
stats = world.step(5)
check(report["disk_count"] == 60 and world.disk_count == 60 and stats["converged"], "build_packing and step")
check(world.counters()["steps"] == report["settle_steps"] + 5, "the counters count the steps")
world.close()

# The run folder of the command, read back.
run = rollcd.load_run(folder)
check(run.finished and run.summary["mu_star"] == written["mu_star"], "load_run: summary")
check(list(run.series) == list(rollcd.SERIES_COLUMNS) and len(run.series["strain"]) == len(rows), "load_run: series")
check(run.units.get("y_wall") == "d" and run.units == rollcd.SERIES_UNITS, "load_run: units")
check(run.config["sample"]["n_particles"] == "100", "load_run: config.ini")
check(len(run.snapshots) >= 1, "load_run: snapshots listed")
last = run.snapshot()
check(len(last["disks"]["x"]) == 100 and last["attributes"]["disk_count"] == 100, "load_run: the last snapshot")
check(numpy.array_equal(numpy.sort(last["disks"]["radius"]), numpy.sort(disks["radius"])),
      "the snapshot's radii are the Python test's")
try:
    rollcd.load_run(work)
    check(False, "a folder without a run is refused")
except FileNotFoundError as error:
    check("config.ini" in str(error), f"not a run folder: {error}")

# A callback's exception stops the run and comes out of run().
class Enough(Exception):
    pass


def stop_at_third(row, seen=[]):
    seen.append(row)
    if len(seen) == 3:
        raise Enough()


test = rollcd.ShearTest(config)
try:
    test.run(on_sample=stop_at_third)
    check(False, "the callback's exception comes out")
except Enough:
    check(len(test.series["strain"]) == 3 and test.summary is None, "stopped at the third row")
test.close()

# Cases and a small study from a loop.
small = rollcd.Config(set={"sample.n_particles": 60, "shear.inertial_number": 5e-3, "shear.strain": 0.03})
summaries = rollcd.study([0.2, 0.5], [0.0], small)
check([(s["mu_s"], s["mu_r"]) for s in summaries] == [(0.2, 0.0), (0.5, 0.0)], "study: the grid in order")
check(all(s["mu_star"] is not None and s["n_particles"] == 60 for s in summaries), "study: summaries")
check(rollcd.run_case(0.5, 0.0, small)["mu_star"] == summaries[1]["mu_star"], "run_case is deterministic")

# The example script.
example = subprocess.run([sys.executable, os.path.join(source, "examples", "python", "shear.py"), "--disks", "80",
                          "--strain", "0.06"], capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=os.path.join(source, "python")))
check(example.returncode == 0 and "mu* = " in example.stdout, f"examples/python/shear.py: {example.stderr[-800:]}")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print(f"{len(failures)} failures")
    sys.exit(1)
print("ok: layouts, version, configurations, the shear test row for row and its summary, arrays, run folders, "
      "callbacks, studies and the example")
