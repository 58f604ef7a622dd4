#!/usr/bin/env python3
"""Bad configurations and overrides, as rollcd shear meets them: each must be
refused with exit status 2 and one line on stderr naming the file and line
(or --set) and the key, before the output folder exists. A few awkward but
valid files (indentation, BOM, CRLF, comments, a 64-bit seed) must be
accepted with the values they spell. Run by ctest (ROLLCD_BIN)."""
import os
import shutil
import subprocess
import sys
import tempfile

BIN = os.environ.get("ROLLCD_BIN")

# (file contents or None, extra arguments, expected fragment of the message).
# The file is t.ini in the working folder, so messages read "t.ini:LINE: ...".
CASES = [
    # --- syntax
    ("[sample\nn_particles = 10\n", [], "t.ini:1: malformed line"),
    ("[sample]\nn_particles = 10\njust words\n", [], "t.ini:3: malformed line"),
    ("[sample]\n= 5\n", [], "t.ini:2: unknown key 'sample.'"),
    ("[sample] trailing\n", [], "t.ini:1: text after the section header"),
    ("[foo]\n", [], "t.ini:1: unknown section '[foo]'"),
    ("[sample]\nseed = 2\n\n[solverr]\nmax_sweeps = 5\n", [], "t.ini:4: unknown section '[solverr]'"),
    ("[]\n", [], "t.ini:1: unknown section '[]'"),
    ("[ sample ]\n", [], "t.ini:1: unknown section '[ sample ]'"),
    ("\ufeff[foo]\n", [], "t.ini:1: unknown section '[foo]'"),
    ("[material]\nmu_s = 0.4\nmu_r = 0.1\nmu_s = 0.5\n", [], "t.ini:4: key 'material.mu_s': set again (first at line 2)"),
    ("preset = default\npreset = estrada2008\n", [], "t.ini:2: key 'preset': set again (first at line 1)"),
    ("mu_s = 0.3\n", [], "t.ini:1: key 'mu_s' is outside any section (it belongs under [material])"),
    ("colour = red\n", [], "t.ini:1: unknown key 'colour' (outside any section)"),
    ("[sample]\nmu_s = 0.3\n", [], "t.ini:2: unknown key 'sample.mu_s' (did you mean material.mu_s?)"),
    ("[shear]\nstrian = 0.3\n", [], "t.ini:2: unknown key 'shear.strian' (did you mean shear.strain?)"),
    (None, ["--set", "shear.inertial_numbr=1e-4"], "--set: unknown key 'shear.inertial_numbr' (did you mean shear.inertial_number?)"),
    ("[shear]\ncolour = red\n", [], "t.ini:2: unknown key 'shear.colour'\n"),
    ("[sample]\npreset = default\n", [], "t.ini:2: unknown key 'sample.preset' (preset goes before any section)"),
    ("[sample]\nseed = 1\0\n", [], "t.ini:2: NUL byte"),
    ("[sample]\n;" + "x" * 250 + "\n", [], "t.ini:2: line longer than 198 characters"),
    ("[sample]\nseed = 1\nd_min = " + "1" * 300 + "\n", [], "t.ini:3: line longer than 198 characters"),
    ("preset = nowhere\n", [], "t.ini:1: key 'preset': unknown preset 'nowhere'"),
    # A retired key is read only at its old default (as finished runs print it).
    ("[faults]\nmax_speed_factor = 50\n", [], "t.ini:2: key 'faults.max_speed_factor' was retired: use faults.max_speed"),
    (None, ["--set", "faults.max_speed_factor=100"], "--set: key 'faults.max_speed_factor' was retired: use faults.max_speed"),
    # --- values
    ("[sample]\nn_particles =\n", [], "t.ini:2: key 'sample.n_particles': empty value (expected an integer)"),
    ("[sample]\nn_particles = -5\n", [], "t.ini:2: key 'sample.n_particles': -5 is out of range"),
    ("[sample]\nn_particles = 1e9\n", [], "t.ini:2: key 'sample.n_particles': 1e9 is out of range"),
    ("[sample]\nn_particles = 12.5\n", [], "t.ini:2: key 'sample.n_particles': '12.5' is not an integer"),
    ("[sample]\nn_particles = 0x10\n", [], "t.ini:2: key 'sample.n_particles': '0x10' is not an integer"),
    ("[sample]\nn_particles = 1e400\n", [], "t.ini:2: key 'sample.n_particles': 1e400 is out of range"),
    ("[sample]\nn_particles = 99999999999999999999\n", [], "key 'sample.n_particles': 99999999999999999999 is out of range"),
    ("[sample]\nseed = -1\n", [], "t.ini:2: key 'sample.seed': -1 is out of range"),
    ("[sample]\nseed = 18446744073709551616\n", [], "key 'sample.seed': 18446744073709551616 is out of range (at most 18446744073709551615)"),
    ("[sample]\nseed = 1e19\n", [], "t.ini:2: key 'sample.seed': '1e19' is not exact"),
    ("[sample]\nseed = 3.5\n", [], "t.ini:2: key 'sample.seed': '3.5' is not an integer"),
    ("[sample]\nd_min = 0\n", [], "t.ini:2: key 'sample.d_min': 0 is out of range (must be > 0"),
    ("[sample]\nd_min = 2\nd_max = 1\n", [], "t.ini:3: key 'sample.d_max': 1 is smaller than sample.d_min = 2"),
    ("[sample]\nd_max = 0.5\n", [], "t.ini:2: key 'sample.d_max': 0.5 is smaller than sample.d_min = 0.6"),
    ("[sample]\nbox_width = 4\n", [], "t.ini:2: key 'sample.box_width': 4 is too narrow for disks of diameter 2.4"),
    ("[sample]\nn_particles = 50\nbox_width = 6\n", ["--set", "sample.d_max=3"],
     "t.ini:3: key 'sample.box_width': 6 is too narrow for disks of diameter 3"),
    ("[sample]\nbox_width = -1\n", [], "t.ini:2: key 'sample.box_width': -1 is out of range"),
    ("[sample]\nbox_width = inf\n", [], "t.ini:2: key 'sample.box_width': 'inf' is not a finite number"),
    ("[sample]\ntop_wall_mass_per_width = 0\n", [], "t.ini:2: key 'sample.top_wall_mass_per_width': 0 is out of range"),
    ("[sample]\nsettle_quench_interval = 0\n", [], "t.ini:2: key 'sample.settle_quench_interval': 0 is out of range"),
    ("[sample]\nsettle_speed_cap = nan\n", [], "t.ini:2: key 'sample.settle_speed_cap': 'nan' is not a finite number"),
    ("[sample]\nsettle_max_sweeps = -1\n", [], "t.ini:2: key 'sample.settle_max_sweeps': -1 is out of range"),
    ("[sample]\nsettle_time_step = -0.01\n", [], "t.ini:2: key 'sample.settle_time_step': -0.01 is out of range"),
    ("[sample]\nsettle_variant = -1\n", [],
     "t.ini:2: key 'sample.settle_variant': '-1' is not one of: solver, serial, coloured, accelerated, coloured-accelerated"),
    (None, ["--set", "sample.settle_variant=colored"], "--set: key 'sample.settle_variant': 'colored' is not one of: solver, serial"),
    ("[material]\nmu_r = -inf\n", [], "t.ini:2: key 'material.mu_r': '-inf' is not a finite number"),
    ("[material]\nwall_mu_s = nan\n", [], "t.ini:2: key 'material.wall_mu_s': 'nan' is not a number or inf"),
    ("[material]\nwall_mu_r = -1\n", [], "t.ini:2: key 'material.wall_mu_r': -1 is out of range"),
    ("[material]\nmu_s = 1e7\n", [], "t.ini:2: key 'material.mu_s': 1e7 is out of range"),
    ("[material]\nmu_s = 0.4 # a comment\n", [], "t.ini:2: key 'material.mu_s': '0.4 # a comment' is not a finite number"),
    ("[shear]\npressure = -1\n", [], "t.ini:2: key 'shear.pressure': -1 is out of range"),
    ("[shear]\ninertial_number = 2\n", [], "t.ini:2: key 'shear.inertial_number': 2 is out of range"),
    ("[shear]\nsteady_fraction = 0\n", [], "t.ini:2: key 'shear.steady_fraction': 0 is out of range"),
    ("[shear]\nsteady_fraction = 1.5\n", [], "t.ini:2: key 'shear.steady_fraction': 1.5 is out of range"),
    ("[shear]\nstrain = 0\n", [], "t.ini:2: key 'shear.strain': 0 is out of range"),
    ("[solver]\ntime_step = -0\n", [], "t.ini:2: key 'solver.time_step': -0 is out of range (must be > 0"),
    ("[solver]\ntime_step = 1e-400\n", [], "t.ini:2: key 'solver.time_step': 1e-400 is out of range (not representable"),
    ("[solver]\ntheta = 0\n", [], "t.ini:2: key 'solver.theta': 0 is out of range"),
    ("[solver]\ntolerance = 2\n", [], "t.ini:2: key 'solver.tolerance': 2 is out of range"),
    ("[solver]\nmax_sweeps = 1.5\n", [], "t.ini:2: key 'solver.max_sweeps': '1.5' is not an integer"),
    ("[solver]\nalert_distance = 0\n", [], "t.ini:2: key 'solver.alert_distance': 0 is out of range"),
    ("[solver]\nvariant = parallel\n", [], "t.ini:2: key 'solver.variant': 'parallel' is not one of: serial, coloured"),
    ("[solver]\nvariant = Serial\n", [], "t.ini:2: key 'solver.variant': 'Serial' is not one of: serial, coloured"),
    ("[solver]\nvariant = 1\n", [], "t.ini:2: key 'solver.variant': '1' is not one of: serial, coloured"),
    ("[solver]\nvariant =\n", [], "t.ini:2: key 'solver.variant': empty value (expected one of: serial, coloured, accelerated, coloured-accelerated)"),
    ("[solver]\ncontacts = gap\n", [], "t.ini:2: key 'solver.contacts': 'gap' is not one of: speculative, plain"),
    ("[solver]\ncontacts =\n", [], "t.ini:2: key 'solver.contacts': empty value (expected one of: speculative, plain)"),
    ("[material]\nrolling_lever = half\n", [],
     "t.ini:2: key 'material.rolling_lever': 'half' is not one of: sum, mean, harmonic_mean"),
    ("[solver]\nthreads = -1\n", [], "t.ini:2: key 'solver.threads': -1 is out of range (must be >= 0, at most 1024)"),
    ("[solver]\nthreads = 2.5\n", [], "t.ini:2: key 'solver.threads': '2.5' is not an integer"),
    ("[solver]\nthreads = 5000\n", [], "t.ini:2: key 'solver.threads': 5000 is out of range"),
    ("[solver]\nthreads = two\n", [], "t.ini:2: key 'solver.threads': 'two' is not an integer"),
    ("[output]\nsample_strain = 0\n", [], "t.ini:2: key 'output.sample_strain': 0 is out of range"),
    ("[output]\nsnapshot_strain = -1\n", [], "t.ini:2: key 'output.snapshot_strain': -1 is out of range"),
    ("[output]\npdf_strain = abc\n", [], "t.ini:2: key 'output.pdf_strain': 'abc' is not a finite number"),
    ("[shear]\nstrain = 1\n[output]\nsample_strain = 2\n", [], "t.ini:4: key 'output.sample_strain': 2 exceeds shear.strain = 1"),
    ("[shear]\ninertial_number = 1e-9\n", ["--set", "solver.time_step=1e-6"],
     "--set: key 'solver.time_step': 1e-06 gives up to 2.4e+13 time steps between measurements"),
    ("[shear]\ninertial_number = 1e-9\n[solver]\ntime_step = 1e-6\n", [],
     "t.ini:4: key 'solver.time_step': 1e-06 gives up to 2.4e+13 time steps between measurements"),
    # --- overrides and the command line
    (None, ["--set", "sample.d_min=3"], "--set: key 'sample.d_min': 3 is larger than sample.d_max = 2.4"),
    (None, ["--set", "sample.box_width=5", "--set", "solver.alert_distance=1"],
     "--set: key 'sample.box_width': 5 is too narrow"),
    (None, ["--set", "shear.strain=0.001"], "--set: key 'shear.strain': 0.001 is below output.sample_strain = 0.01"),
    (None, ["--set"], "--set needs a value"),
    (None, ["--set", "material"], "--set 'material': expected section.key=value"),
    (None, ["--set", "=1"], "--set '=1': expected section.key=value"),
    (None, ["--set", ".mu_s=1"], "--set '.mu_s=1': expected section.key=value"),
    (None, ["--set", "material.=1"], "--set 'material.=1': expected section.key=value"),
    (None, ["--set", "material.mu_s="], "--set: key 'material.mu_s': empty value (expected a finite number)"),
    (None, ["--set", "material.mu_s=0.4x"], "--set: key 'material.mu_s': '0.4x' is not a finite number"),
    (None, ["--set", "material.mu_s=1e999"], "--set: key 'material.mu_s': 1e999 is out of range"),
    (None, ["--set", "sample.n_particles=2.5"], "--set: key 'sample.n_particles': '2.5' is not an integer"),
    (None, ["--set", "sample.n_particles=1"],
     "--set: key 'sample.n_particles': 1 disks cannot make a sheared sample: at least 20, for a few layers between the walls"),
    ("[sample]\nn_particles = 19\n", [], "t.ini:2: key 'sample.n_particles': 19 disks cannot make a sheared sample"),
    ("[sample]\nbox_width = 9\n", [],
     "t.ini:2: key 'sample.box_width': 9 holds fewer than 4 of the largest disks side by side (needs at least 4 d_max = 9.6)"),
    ("[sample]\nbox_width = 10\n", ["--set", "sample.d_max=2.6"],
     "t.ini:2: key 'sample.box_width': 10 holds fewer than 4 of the largest disks side by side (needs at least 4 d_max = 10.4)"),
    (None, ["--set", "solver.variant=colored"], "--set: key 'solver.variant': 'colored' is not one of: serial, coloured"),
    (None, ["--set", "material.rolling_lever=2"], "--set: key 'material.rolling_lever': '2' is not one of: sum, mean"),
    (None, ["--set", "solver.contacts=Plain"], "--set: key 'solver.contacts': 'Plain' is not one of: speculative, plain"),
    (None, ["--set", "solver.variant="], "--set: key 'solver.variant': empty value (expected one of: serial, coloured, accelerated, coloured-accelerated)"),
    (None, ["--set", "solver.threads=-3"], "--set: key 'solver.threads': -3 is out of range"),
    (None, ["--set", "variant.solver=serial"], "--set: unknown key 'variant.solver'"),
    (None, ["--set", "sample.threads=2"], "--set: unknown key 'sample.threads' (did you mean solver.threads?)"),
    (None, ["--set", "x.y=1"], "--set: unknown key 'x.y'"),
    (None, ["--set", "sample.mu_r=1"], "--set: unknown key 'sample.mu_r' (did you mean material.mu_r?)"),
    (None, ["--set", "a." + "b" * 100 + "=1"], "unknown key"),
    (None, ["--set", "material.mu_s=0.3", "--set", "material.mu_r=-2"], "--set: key 'material.mu_r': -2 is out of range"),
    ("[material]\nmu_s = -1\n", ["--set", "material.mu_r=-2"], "t.ini:2: key 'material.mu_s'"),
    (None, ["--preset"], "--preset needs a value"),
    (None, ["--preset", "bogus"], "unknown preset 'bogus'"),
    (None, ["-o"], "-o needs a value"),
    (None, ["--frobnicate"], "unknown option '--frobnicate'"),
    ("[sample]\nseed = 2\n", ["t.ini"], "more than one configuration file"),
    (None, ["."], ".: is a directory, not a configuration file"),
    (None, ["missing.ini"], "missing.ini: cannot open: No such file or directory"),
    (";\n" * 600000, [], "t.ini: larger than 1048576 bytes"),
    ("\x89HDF\r\n\x1a\n\0\0\0\0\0\x08\x08\0\x04\0\x10\0", [], "t.ini:1: malformed line"),
]

# Valid but awkward files, run for a few steps: (contents, key = value lines
# config.ini must hold).
TINY_RUN = ["--set", "sample.n_particles=20", "--set", "sample.settle_max_steps=50", "--set", "shear.strain=0.002",
            "--set", "output.sample_strain=0.001", "--set", "shear.inertial_number=0.01"]
ACCEPTED = [
    ("[material]\n  mu_s = 0.3\n  mu_r = 0.05\n\t wall_mu_r = 2\n", ["mu_s = 0.3", "mu_r = 0.05", "wall_mu_r = 2"]),
    ("\ufeff; comment\r\n# another\r\n[sample]\r\nseed = 18446744073709551615\r\n[material]\r\n"
     "mu_s : 0.25 ; inline comment\r\nwall_mu_s = inf\r\n",
     ["seed = 18446744073709551615", "mu_s = 0.25", "wall_mu_s = inf"]),
    ("[sample]\nseed = +1e3\n[sample]\nd_min = 0.8\n", ["seed = 1000", "d_min = 0.8"]),
    ("[solver]\nvariant = coloured \nthreads = 2\n", ["variant = coloured", "threads = 2"]),
    ("[solver]\nvariant=serial\nthreads = 0\n", ["variant = serial", "threads = 0"]),
    ("[sample]\nsettle_variant = accelerated\n", ["settle_variant = accelerated", "variant = coloured-accelerated"]),
    ("[sample]\nsettle_variant = solver\n[solver]\nvariant = serial\n", ["settle_variant = solver", "variant = serial"]),
    # Stored as 0, serial must not read back as "solver" (stored as -1).
    ("[sample]\nsettle_variant = serial\n", ["settle_variant = serial", "variant = coloured-accelerated"]),
    # A finished run's config.ini from before faults.max_speed: the old default reads as the new one.
    ("[faults]\nmax_speed_factor = 100\n", ["max_speed = 10"]),
    # One key for the pressure of both the settling and the shear.
    ("[shear]\npressure = 2.5\n", ["pressure = 2.5"]),
]


def run(work, args):
    return subprocess.run([BIN, "shear"] + args, cwd=work, capture_output=True, timeout=120)


def main():
    if not BIN:
        print("test_cli_config_errors: ROLLCD_BIN must be set (ctest sets it)", file=sys.stderr)
        return 1
    failures = 0
    work = tempfile.mkdtemp(prefix="rollcd-config-errors-")
    try:
        for k, (text, args, expected) in enumerate(CASES):
            case_dir = os.path.join(work, "case-%d" % k)
            os.mkdir(case_dir)
            if text is not None:
                with open(os.path.join(case_dir, "t.ini"), "wb") as f:
                    f.write(text.encode("utf-8"))
            out = os.path.join(case_dir, "out")
            full = (["t.ini"] if text is not None else []) + args + ([] if args == ["-o"] else ["-o", out])
            r = run(case_dir, full)
            err = r.stderr.decode("utf-8", "replace")
            problems = []
            if r.returncode != 2:
                problems.append("exit status %d" % r.returncode)
            if err.count("\n") != 1 or not err.endswith("\n"):
                problems.append("not one line")
            if not err.startswith("rollcd shear: "):
                problems.append("not prefixed 'rollcd shear: '")
            if expected not in err:
                problems.append("expected %r" % expected)
            if r.stdout:
                problems.append("wrote to stdout")
            left = sorted(set(os.listdir(case_dir)) - {"t.ini"})
            if left:
                problems.append("left %s behind" % left)
            if problems:
                failures += 1
                print("case %d %s: %s; stderr: %r" % (k, full, ", ".join(problems), err))
        for k, (text, wanted) in enumerate(ACCEPTED):
            case_dir = os.path.join(work, "ok-%d" % k)
            os.mkdir(case_dir)
            with open(os.path.join(case_dir, "t.ini"), "wb") as f:
                f.write(text.encode("utf-8"))
            r = run(case_dir, ["t.ini"] + TINY_RUN + ["-o", "out"])
            resolved = ""
            if r.returncode == 0:
                with open(os.path.join(case_dir, "out", "config.ini")) as f:
                    resolved = f.read().splitlines()
            missing = [w for w in wanted if w not in resolved]
            if r.returncode != 0 or missing:
                failures += 1
                print("accepted case %d: exit %d, missing %s; stderr: %r" %
                      (k, r.returncode, missing, r.stderr.decode("utf-8", "replace")))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("%d bad inputs, %d awkward valid files: %d failures" % (len(CASES), len(ACCEPTED), failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
