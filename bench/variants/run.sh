#!/usr/bin/env bash
# Does the coloured-accelerated variant give the default's mu* on the quick
# test? Runs examples/quick.ini (300 disks, (0.4, 0.1), I = 5e-3, gamma = 1)
# at seeds SEEDS (default 1 2 3 4) with the default (accelerated) variant
# and with the coloured-accelerated one on one thread, the two variants of a
# seed at the same time, one per core, and prints each run's mu* and solver
# line. About 7 minutes on 2 cores. Results: docs/VALIDATION.md, 2026-12-21.
# CONFIG (default examples/quick.ini) runs another configuration, EXTRA adds
# --set options to both variants' runs (split at spaces), VARIANTS (default
# "accelerated coloured-accelerated") picks the variants; the runs go two
# at a time, one per core.
# bench/variants/summarise.py OUT reads the runs' summaries and time series.
#
#   bash bench/variants/run.sh OUT [BUILD]
#   CONFIG=results/estrada2008-reduced/cases/mus0.40_mur0.10_r0/config.ini \
#     EXTRA="--set shear.strain=1" SEEDS="1 2 3 4" bash bench/variants/run.sh OUT
set -euo pipefail
out=$(realpath -m "${1:?usage: run.sh OUT [BUILD]}")
build=$(realpath "${2:-./build}")
root=$(git -C "$(dirname "${BASH_SOURCE[0]}")" rev-parse --show-toplevel)
mkdir -p "$out"
cd "$root"
config=${CONFIG:-examples/quick.ini}
read -ra extra <<< "${EXTRA:-}"
# shellcheck source=bench/two_at_a_time.sh
source "$root/bench/two_at_a_time.sh"
read -ra variants <<< "${VARIANTS:-accelerated coloured-accelerated}"
core=0
for seed in ${SEEDS:-1 2 3 4}; do
  for variant in "${variants[@]}"; do
    options=(--set sample.seed="$seed" "${extra[@]}")
    [ "$variant" = accelerated ] || options+=(--set solver.variant="$variant" --set solver.threads=1)
    taskset -c "$core" "$build/rollcd" shear "$config" -o "$out/$variant-seed$seed" "${options[@]}" \
      > "$out/$variant-seed$seed.log" 2>&1 & two_at_a_time_started $!
    core=$((1 - core))
  done
done
two_at_a_time_finish
for seed in ${SEEDS:-1 2 3 4}; do
  for variant in "${variants[@]}"; do
    log="$out/$variant-seed$seed.log"
    printf '%-21s seed %s: %s; %s\n' "$variant" "$seed" "$(grep -o 'mu\* = [0-9.-]*' "$log")" \
      "$(grep -o '^solver: .*' "$log")"
  done
done
