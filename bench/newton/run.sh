#!/usr/bin/env bash
# Would a semismooth Newton method beat the NLGS on rollcd's own problems?
# Exports the last step's contact problem of two settled packings (200 and
# 1,000 disks, mu_s = 0.4, no rolling resistance, walls at 10, as in
# docs/PERFORMANCE.md's Siconos section) and runs newton_compare
# (bench/newton/newton_compare.c) on both with three of Siconos's settings
# for its Alart-Curnier Newton: its defaults, the extragradient first, and
# rho from the split spectral norm. (Its adaptive rho and the Armijo line
# search abort inside Siconos 4.4 on the 200-disk problem.)
# Results: docs/PERFORMANCE.md, "Tried and not kept" (a semismooth Newton method).
#
#   apt-get install libsiconos-numerics-dev      # also brings CHOLMOD
#   bash scripts/build.sh build -DCMAKE_BUILD_TYPE=Release
#   bash bench/newton/run.sh OUT [BUILD]
#
# About 6 minutes on one core (the exports take 2 of them). The last two
# passes stop Newton after one iteration, to show where a single step lands.
# A file the program cannot read fails the script (pipefail). The packings
# are settled and stepped by the accelerated variant, the default when the
# results were taken (2026-12-24, before e57701b), so that they stay the
# same problems.
set -euo pipefail
out=$(realpath -m "${1:?usage: run.sh OUT [BUILD]}")
root=$(git -C "$(dirname "${BASH_SOURCE[0]}")" rev-parse --show-toplevel)
build=$(realpath "${2:-$root/build}")
[[ -x "$build/newton_compare" ]] || { echo "run.sh: $build/newton_compare is not built (needs Siconos and CHOLMOD)" >&2; exit 2; }
mkdir -p "$out"
for disks in 200 1000; do
  dat="$out/own${disks}_walls10_norolling.dat"
  [[ -f "$dat" ]] || "$build/rollcd" export-problem -o "$dat" --disks "$disks" --mu-r 0 --wall-mu-s 10 --wall-mu-r 0 \
    --variant accelerated \
    | tee "$out/own${disks}_export.txt"
done
{
  echo "# newton_compare, $(date -u +%Y-%m-%d), commit $(git -C "$root" rev-parse --short HEAD), $(nproc) cores: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2-)"
  for settings in "" "--extragradient-first" "--rho split-spectral-norm"; do
    name=${settings:-defaults}
    name=${name#--}
    name=${name// /-}
    echo "## Siconos NSN-AC settings: ${settings:-its defaults}"
    OPENBLAS_NUM_THREADS=1 "$build/newton_compare" --repeat 3 --newton-max-iter 200 --hybrid 32,128 $settings \
      --csv "$out/newton-$name.csv" "$out/own200_walls10_norolling.dat" "$out/own1000_walls10_norolling.dat"
  done
  # Where one Newton step from each start lands (its errors, not its time).
  echo "## Siconos NSN-AC, its defaults, one iteration"
  OPENBLAS_NUM_THREADS=1 "$build/newton_compare" --repeat 1 --newton-max-iter 1 --hybrid 32,128 \
    "$out/own200_walls10_norolling.dat" "$out/own1000_walls10_norolling.dat"
  echo "## Siconos NSN-AC, no line search, one iteration"
  OPENBLAS_NUM_THREADS=1 "$build/newton_compare" --repeat 1 --newton-max-iter 1 --hybrid 32,128 --linesearch none \
    "$out/own200_walls10_norolling.dat" "$out/own1000_walls10_norolling.dat"
} | tee "$out/newton.txt"
