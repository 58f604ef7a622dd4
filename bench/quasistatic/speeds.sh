#!/usr/bin/env bash
# The largest disk speed of the quick test (examples/quick.ini, 300 disks)
# from I = 1e-5 to 1e-1, against the top wall's speed, both in sqrt(sigma/rho)
# (summary.json's max_disk_speed and wall_velocity): the evidence behind
# the runaway rule (faults.max_speed, docs/LAB.md "Faults").
#   bash bench/quasistatic/speeds.sh [BUILD] > RESULT.txt
set -euo pipefail
cd "$(dirname "$0")/../.."
. scripts/python.sh
bin=${1:-build}/rollcd
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "# $(git rev-parse --short HEAD), $(nproc) cores, rollcd shear examples/quick.ini"
echo "inertial_number,strain,steps,sweeps_mean,wall_velocity,max_disk_speed,max_over_wall,max_overlap,mu_star"
for run in 1e-1:1.0 1e-2:1.0 1e-3:0.5 1e-4:0.3 1e-5:0.03; do
  inum=${run%%:*} gamma=${run##*:}
  "$bin" shear examples/quick.ini --set shear.inertial_number="$inum" --set shear.strain="$gamma" \
    --set output.snapshot_strain=0 -o "$work/$inum" > /dev/null
  "$ROLLCD_PYTHON" - "$work/$inum/summary.json" "$inum" "$gamma" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]},{sys.argv[3]},{s['steps']},{s['sweeps_mean']:.1f},{s['wall_velocity']:.4g},"
      f"{s['max_disk_speed']:.4g},{s['max_disk_speed'] / s['wall_velocity']:.1f},{s['max_overlap']:.2e},"
      f"{s['mu_star']:.4f}")
PY
done
