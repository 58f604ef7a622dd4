#!/usr/bin/env bash
# Cachegrind's cache and branch simulation of the NLGS sweeps, per contact
# update, for bench scenes (docs/PERFORMANCE.md, "What cachegrind says"). The counts are simulated, so they do not depend on the load of the
# machine, unlike the bench's rates; a run takes a few minutes.
#
#   bash bench/cachegrind/run.sh OUT [BUILD] [SCENE ...]
#
# BUILD (default ./build) holds rollcd_bench; SCENE defaults to packing_1k
# and packing_10k. Each scene settles for 3 steps only and measures 2 cold
# and 2 shear steps with the accelerated variant; the last-level cache is
# simulated as a 512 kB 8-way one, the size of one core's L2 on
# the development VM, so that "LL" misses are the misses of a core's own
# caches. Writes OUT/SCENE.cachegrind, OUT/SCENE.csv and prints
# per_update.py's table for each scene, for the functions named in
# FUNCTIONS (default: per_update.py's, the accelerated variant's sweep and
# the rest of its solve; a build that inlines its sweep needs
# FUNCTIONS=rcdContacts_SolveAccelerated).
set -euo pipefail
out=${1:?usage: run.sh OUT [BUILD] [SCENE ...]}
build=${2:-./build}
shift $(( $# >= 2 ? 2 : 1 ))
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(packing_1k packing_10k)
here=$(dirname "$0")
. "$(dirname "$0")/../../scripts/python.sh"
mkdir -p "$out"
for scene in "${scenes[@]}"; do
  valgrind --tool=cachegrind --cache-sim=yes --branch-sim=yes --LL=524288,8,64 \
    --cachegrind-out-file="$out/$scene.cachegrind" \
    "$build/rollcd_bench" --scene "$scene" --solver accelerated --settle-steps 3 --startup-steps 0 \
    --repeat 1 --steps 2 --csv "$out/$scene.csv" > "$out/$scene.log" 2>&1
  # shellcheck disable=SC2086  # FUNCTIONS is a list of names
  "$ROLLCD_PYTHON" "$here/per_update.py" "$out/$scene.cachegrind" "$out/$scene.csv" ${FUNCTIONS:-}
done
