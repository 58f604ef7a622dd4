#!/usr/bin/env bash
# The readings of the two stop rules side by side: the main job's
# configuration (examples/quasistatic.ini: 300 disks, (0.4, 0.1), I = 1e-4,
# gamma = 0.5) with seeds 1..N under solver.stop = change and residual, one
# run at a time; then compare.py's table. About 50 s a run on the 2-core VM.
#
#   bash bench/stopping/seeds.sh ROLLCD OUT_DIR [N]
#   /usr/bin/python3 bench/stopping/compare.py OUT_DIR
set -euo pipefail
cd "$(dirname "$0")/../.."
rollcd=$1 out=$2 seeds=${3:-5}
mkdir -p "$out"
for seed in $(seq 1 "$seeds"); do
  for rule in change residual; do
    dir=$out/s$seed-$rule
    [ -f "$dir/summary.json" ] && continue
    "$rollcd" shear examples/quasistatic.ini --set sample.seed="$seed" --set solver.stop="$rule" -o "$dir" > "$dir.log" 2>&1
  done
done
