#!/usr/bin/env bash
# Does the coloured-accelerated variant give the accelerated variant's mu*
# on the quick test? Runs examples/quick.ini (300 disks, (0.4, 0.1),
# I = 5e-3, gamma = 1) at seeds SEEDS (default 1 2 3 4) with each variant of
# VARIANTS (default "accelerated coloured-accelerated": the accelerated
# variant and the colour order, the colour order on one thread), two runs
# at a time, one per core (by default the two variants of a seed
# together), and prints each run's mu* and solver line. About 7 minutes on
# 2 cores. Results: docs/VALIDATION.md, "Solver variants". CONFIG
# (default examples/quick.ini) runs another configuration, EXTRA adds --set
# options to every run (split at spaces); each run's variant is set after
# them.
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
    options=(--set sample.seed="$seed" "${extra[@]}" --set solver.variant="$variant")
    [ "$variant" = accelerated ] || options+=(--set solver.threads=1)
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
