#!/usr/bin/env bash
# rollcd against LAMMPS at the article's inertial number I = 1e-4, in one
# run, on the same settled packing (docs/PERFORMANCE.md, "Quasi-static
# shear"): mu_s 0.4, mu_r 0.3, walls with mu = inf, gamma = 0.01 from rest,
# rollcd's default solver.
#
#   bash bench/lammps/quasistatic.sh N [OUT_DIR]        (N: 1000 or 7500)
#
# 1. rollcd settles the sample and stops one step into the shear, for the
#    snapshot LAMMPS starts from (run.sh's step 1);
# 2. rollcd shears the same packing (the same binary and settings settle
#    it bit for bit the same) to gamma = 0.01 at I = 1e-4;
# 3. run.sh runs LAMMPS from the snapshot with -var inum 1e-4 -var gmax 0.01.
# Prints both shear times per unit strain and their ratio, and writes
# OUT_DIR/comparison.json. Both programs run one at a time on one core.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../../scripts/python.sh"
root=$(cd "$here/../.." && pwd)
n=${1:?usage: quasistatic.sh N [OUT_DIR]}
out=${2:-${TMPDIR:-/tmp}/rollcd-lammps-qs-$n}
ROLLCD=${ROLLCD:-$root/build/rollcd}
rollcd_python_check
mkdir -p "$out"
out=$(cd "$out" && pwd)
case_args=(--set sample.n_particles="$n" --set material.mu_s=0.4 --set material.mu_r=0.3
           --set shear.inertial_number=1e-4)
# At the article's size the case is the estrada2008 preset itself (7,500
# disks, 100 <d> wide, dt = 0.01, I = 1e-4) at this friction pair, cut short.
[ "$n" = 7500 ] && case_args=(--preset estrada2008 --set material.mu_s=0.4 --set material.mu_r=0.3)
rm -rf "$out/rollcd_packing" "$out/rollcd"
echo "quasistatic.sh: rollcd settles $n disks for the snapshot"
nice -n 5 "$ROLLCD" shear "${case_args[@]}" --set shear.strain=1e-5 --set output.sample_strain=1e-5 \
    -o "$out/rollcd_packing" > "$out/rollcd_packing.log"
echo "quasistatic.sh: rollcd shears to gamma = 0.01"
nice -n 5 "$ROLLCD" shear "${case_args[@]}" --set shear.strain=0.01 --set output.sample_strain=0.001 \
    -o "$out/rollcd" > "$out/rollcd.log"
echo "quasistatic.sh: LAMMPS shears to gamma = 0.01"
ROLLCD_SNAPSHOT=$out/rollcd_packing/snapshots/snapshot_00000.h5 \
    bash "$here/run.sh" "$out/lammps" -var inum 1e-4 -var gmax 0.01 > "$out/lammps.log"
"$ROLLCD_PYTHON" - "$out" "$("$ROLLCD" --version)" <<'PY'
import json, sys
out, version = sys.argv[1], sys.argv[2]
r = json.load(open(f"{out}/rollcd/summary.json"))
l = json.load(open(f"{out}/lammps/results.json"))
rollcd_per_strain = r["shear_wall_time_s"] / r["strain"]
lammps_per_strain = l["shear_loop_wall_s"] / l["strain"]
c = {"disks": r["n_particles"], "rollcd": version, "lammps": l["program"],
     "rollcd_shear_wall_s": r["shear_wall_time_s"], "rollcd_strain": r["strain"], "rollcd_steps": r["steps"],
     "rollcd_sweeps_mean": r["sweeps_mean"], "rollcd_mu_star": r["mu_star"], "rollcd_max_overlap": r["max_overlap"],
     "lammps_shear_loop_wall_s": l["shear_loop_wall_s"], "lammps_strain": l["strain"],
     "lammps_shear_steps": l["shear_steps"], "lammps_mu_star": l["mu_star"],
     "rollcd_s_per_unit_strain": rollcd_per_strain, "lammps_s_per_unit_strain": lammps_per_strain,
     "ratio_per_unit_strain": lammps_per_strain / rollcd_per_strain}
json.dump(c, open(f"{out}/comparison.json", "w"), indent=2)
print(json.dumps(c, indent=2))
PY
