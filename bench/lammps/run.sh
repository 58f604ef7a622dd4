#!/usr/bin/env bash
# rollcd's shear test in LAMMPS, from rollcd's own settled packing.
#
#   bash bench/lammps/run.sh [OUT_DIR] [-var NAME VALUE]...
#
# 1. rollcd settles its sample (the same command line as the comparison run,
#    stopped one or two steps into the shear) and writes the snapshot;
#    skipped when ROLLCD_SNAPSHOT=FILE.h5 names one.
# 2. make_data.py turns it into OUT_DIR/sample.data and OUT_DIR/coeffs.in.
# 3. LAMMPS (one core: OMP_NUM_THREADS=1, no mpirun, nice -n 5) runs shear.in.
# 4. analyze.py writes OUT_DIR/results.json, results.csv and frames.csv.
#
# Environment: ROLLCD (rollcd binary; default build-lmp/rollcd, built with
# scripts/build.sh when missing), LMP (default lmp), ROLLCD_PYTHON
# (scripts/python.sh; needs numpy and h5py), NICE (default 5), ROLLCD_SNAPSHOT.
# Extra arguments go to LAMMPS, e.g. "-var gmax 0.1" for a shorter run.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../../scripts/python.sh"
root=$(cd "$here/../.." && pwd)
out=${1:-${TMPDIR:-/tmp}/rollcd-lammps}
[[ $# -gt 0 ]] && shift
mkdir -p "$out"
out=$(cd "$out" && pwd)
rollcd_python_check
LMP=${LMP:-lmp}
NICE=${NICE:-5}
command -v "$LMP" >/dev/null || { echo "run.sh: $LMP not found (apt-get install -y lammps)" >&2; exit 2; }

# The rollcd case this mirrors (issue 5): 1000 disks, mu_s 0.4, mu_r 0.3, I 1e-3.
# The accelerated variant settles the packing LAMMPS starts from, as it did
# for every rerun in README.md here (4055f08 on; the default variant before
# e57701b; the first run, results/, predates the variants: serial sweep).
rollcd_case=(--set sample.n_particles=1000 --set material.mu_s=0.4 --set material.mu_r=0.3
             --set shear.inertial_number=1e-3 --set solver.variant=accelerated)

snapshot=${ROLLCD_SNAPSHOT:-}
if [[ -z $snapshot ]]; then
    ROLLCD=${ROLLCD:-$root/build-lmp/rollcd}
    if [[ ! -x $ROLLCD ]]; then
        bash "$root/scripts/build.sh" "$root/build-lmp" -DCMAKE_BUILD_TYPE=Release
    fi
    rm -rf "$out/rollcd_packing"
    echo "run.sh: settling rollcd's packing ($ROLLCD)"
    nice -n "$NICE" "$ROLLCD" shear "${rollcd_case[@]}" --set shear.strain=1e-5 --set output.sample_strain=1e-5 \
        -o "$out/rollcd_packing" > "$out/rollcd_packing.log"
    snapshot=$out/rollcd_packing/snapshots/snapshot_00000.h5
fi

"$ROLLCD_PYTHON" "$here/make_data.py" --from-h5 "$snapshot" --mu-r 0.3 --out "$out"

vars=$("$ROLLCD_PYTHON" - "$out/sample.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
r = []
with open(sys.argv[1].replace("sample.json", "sample.data")) as f:
    for line in f:
        w = line.split()
        if len(w) == 7 and w[0].isdigit() and int(w[1]) <= s["n_types_disks"]:
            r.append(0.5 * float(w[2]))
print(f"-var dmean {s['mean_diameter']!r} -var L {s['box_width']!r} -var rmin {min(r)!r} "
      f"-var nt {s['n_types_disks']} -var rhow {s['wall_disk_density_disc']!r} -var aw {s['wall_radius']!r}")
EOF
)

cp "$here/shear.in" "$out/shear.in"
echo "run.sh: LAMMPS in $out (log.lammps)"
start=$(date +%s.%N)
# shellcheck disable=SC2086
OMP_NUM_THREADS=1 nice -n "$NICE" "$LMP" -in "$out/shear.in" -log "$out/log.lammps" -screen none \
    -var dir "$out" $vars "$@"
end=$(date +%s.%N)
"$ROLLCD_PYTHON" - "$out/run.json" "$start" "$end" "$LMP" <<'EOF'
import json, os, platform, socket, sys, time
json.dump({"lmp_wall_s": float(sys.argv[3]) - float(sys.argv[2]), "lmp": sys.argv[4],
           "date": time.strftime("%Y-%m-%d %H:%M:%S %Z"), "host": platform.platform(),
           "cpus": os.cpu_count(), "loadavg_at_end": os.getloadavg()}, open(sys.argv[1], "w"), indent=2)
EOF
"$ROLLCD_PYTHON" "$here/analyze.py" "$out"
