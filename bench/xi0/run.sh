#!/usr/bin/env bash
# xi0 and the weak network's anisotropy against the inertial number, on the
# quick test without rolling resistance (300 disks, mu_s = 0.4, mu_r = 0,
# walls 10 as in the article study, gamma = 0.5): docs/REPRODUCTION.md,
# "xi0 and the inertial number". Not part of the test suite (about 40 min of
# one core for the eight runs, most of it at I = 5e-4). The accelerated
# variant, as in the article study it is set beside (and the default before
# e57701b, when the results were taken).
#
#   bash bench/xi0/run.sh OUT [-j N]      then   python3 bench/xi0/table.py OUT
set -euo pipefail
cd "$(dirname "$0")/../.."
. scripts/python.sh
out=${1:?usage: bench/xi0/run.sh OUT [-j N]}
jobs=${3:-1}
[ "${2:-}" = "-j" ] || jobs=1
bash scripts/build.sh build -DCMAKE_BUILD_TYPE=Release
mkdir -p "$out"
for seed in 1 2; do
  for inertial in 5e-3 2e-3 1e-3 5e-4; do
    echo "$inertial $seed"
  done
done | xargs -P "$jobs" -n 2 sh -c '
  dir="$0/I$1_seed$2"
  [ -f "$dir/summary.json" ] && exit 0
  ./build/rollcd shear examples/quick.ini --set solver.variant=accelerated --set material.mu_r=0 --set material.wall_mu_s=10 \
    --set material.wall_mu_r=10 --set shear.inertial_number=$1 --set shear.strain=0.5 --set sample.seed=$2 \
    -o "$dir" > "$dir.log" 2>&1 || { echo "run I=$1 seed $2 failed: $dir.log" >&2; exit 1; }' "$out"
"$ROLLCD_PYTHON" bench/xi0/table.py "$out"
