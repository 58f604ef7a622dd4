#!/usr/bin/env bash
# Does the shear strength depend on the NLGS stopping tolerance, beyond the
# spread between samples? docs/VALIDATION.md ("The largest overlap and the
# solver tolerance") found mu* 0.06 higher at tolerance 2e-5 than at 1e-4 in
# single 300-disk runs and left open whether that is a solver bias or the
# divergence of two trajectories of a small sample. This runs replicas.
#
#   bash bench/tolerance/run.sh OUT [ROLLCD]
#
# The quick test's sample (300 disks, I = 5e-3, gamma = 1) with the reduced
# study's wall coefficients (10), seeds 1-3, at each pair of PAIRS and each
# tolerance of TOLERANCES (the tight one with 5,000 sweeps, as in
# VALIDATION.md). Finished runs are skipped, so the script resumes. The
# table is bench/tolerance/summarise.py OUT. The accelerated variant, the
# study's (and the default before e57701b, when the results were taken).
set -euo pipefail
out=${1:?usage: run.sh OUT [ROLLCD]}
rollcd=${2:-./build/rollcd}
pairs=${PAIRS:-"0.4:0.5 0.8:0.5"}
seeds=${SEEDS:-"1 2 3"}
tolerances=${TOLERANCES:-"1e-4:1000 2e-5:5000"}
mkdir -p "$out"
for pair in $pairs; do
  for tol in $tolerances; do
    for seed in $seeds; do
      name="mus${pair%%:*}_mur${pair##*:}_tol${tol%%:*}_seed$seed"
      [[ -f "$out/$name/summary.json" ]] && continue
      rm -rf "$out/$name.part"
      "$rollcd" shear examples/quick.ini \
        --set material.mu_s="${pair%%:*}" --set material.mu_r="${pair##*:}" \
        --set material.wall_mu_s=10 --set material.wall_mu_r=10 \
        --set sample.seed="$seed" --set solver.variant=accelerated \
        --set solver.tolerance="${tol%%:*}" --set solver.max_sweeps="${tol##*:}" \
        -o "$out/$name.part" > "$out/$name.log" 2>&1
      mv "$out/$name.part" "$out/$name"
      echo "$name: $(grep -h 'steady state' "$out/$name.log")"
    done
  done
done
