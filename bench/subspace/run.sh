#!/usr/bin/env bash
# Can a Krylov step on the face that the sweeps have found (the contacts'
# open / sticking / sliding / rolling statuses held, the contact laws then
# linear) cut the sweeps a step? face_krylov.patch (an experiment, not in
# the engine; its header lists the knobs) adds such a step to the
# accelerated variant (the default at 712e7b3) every PERIOD sweeps, kept
# only where it lowers the natural-map residual. Results:
# docs/PERFORMANCE.md, 2026-12-21.
#
#   bash bench/subspace/run.sh OUT
#
# Builds the patched rollcd_step_log (bench/build_patched.sh, on the
# commit the patch was made on), then runs the quick test to gamma = 0.1 at
# each pair of PAIRS with each variant below, two runs at a time, and prints
# each run's summary line, its Krylov counts and its wall time. "control"
# takes a step of no Krylov iterations (so kept only where the projection
# alone lowers the residual): what the schedule costs by itself. About 8
# minutes on 2 cores.
set -euo pipefail
out=$(realpath -m "${1:?usage: run.sh OUT}")
pairs=${PAIRS:-"0.4:0.1 0.8:0.6"}
# name and environment of each variant; "engine" is the engine bit for bit.
variants=(
  "engine RCD_EXP_PERIOD=0"
  "control RCD_EXP_PERIOD=20 RCD_EXP_ITER=0"
  "cg10 RCD_EXP_PERIOD=20 RCD_EXP_ITER=10"
  "cg10-unbounded RCD_EXP_PERIOD=20 RCD_EXP_ITER=10 RCD_EXP_NOBOUND=1"
  "minres10 RCD_EXP_PERIOD=20 RCD_EXP_ITER=10 RCD_EXP_MINRES=1"
  "minres3 RCD_EXP_PERIOD=20 RCD_EXP_ITER=3 RCD_EXP_MINRES=1"
  "minres3-momentum RCD_EXP_PERIOD=20 RCD_EXP_ITER=3 RCD_EXP_MINRES=1 RCD_EXP_KEEPMOMENTUM=1"
)
root=$(git -C "$(dirname "${BASH_SOURCE[0]}")" rev-parse --show-toplevel)
bash "$root/bench/build_patched.sh" "$root/bench/subspace/face_krylov.patch" 712e7b3 "$out" rollcd_step_log
# shellcheck source=bench/two_at_a_time.sh
source "$root/bench/two_at_a_time.sh"
for variant in "${variants[@]}"; do
  read -r name settings <<< "$variant"
  for pair in $pairs; do
    mus=${pair%%:*} mur=${pair##*:}
    log="$out/${name}_mus${mus}_mur${mur}.log"
    [[ -f "$log.done" ]] && continue
    # shellcheck disable=SC2086 # settings is a list of NAME=VALUE words
    ( cd "$root" && /usr/bin/time -f "wall %e s" -o "$log.time" env $settings "$out/build/rollcd_step_log" \
        examples/quick.ini "$log" material.mu_s="$mus" material.mu_r="$mur" shear.strain=0.1 2> "$log.err" \
        && touch "$log.done" ) &
    two_at_a_time_started $!
  done
done
two_at_a_time_finish
for variant in "${variants[@]}"; do
  read -r name settings <<< "$variant"
  for pair in $pairs; do
    mus=${pair%%:*} mur=${pair##*:}
    log="$out/${name}_mus${mus}_mur${mur}.log"
    echo "$name (mu_s, mu_r) = ($mus, $mur): $(tail -n 1 "$log")"
    echo "    $(tail -n 1 "$log.err"); $(cat "$log.time")"
  done
done
