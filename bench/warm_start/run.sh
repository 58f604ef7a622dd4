#!/usr/bin/env bash
# Would a warm start predicted from the last two steps need fewer sweeps
# than the last step's impulses alone? predict.patch (an experiment, not
# in the engine) warm-starts each contact that carried a load in both of
# the last two steps from r + alpha (r - r_prev), projected onto its
# admissible set, alpha read from RCD_EXP_PREDICT (0: the engine's warm
# start, bit for bit). Closing rounds restart from the step's own
# solution, as in the engine. Results: docs/PERFORMANCE.md, 2026-12-21.
#
#   bash bench/warm_start/run.sh OUT
#
# Builds the patched rollcd_step_log (bench/build_patched.sh, on the
# commit the patch was made on), then runs the quick test to gamma = 0.6
# (one trajectory each) at each pair of PAIRS and each alpha of ALPHAS, two runs at a time, and
# prints each log's summary line. About 8 minutes on 2 cores.
set -euo pipefail
out=$(realpath -m "${1:?usage: run.sh OUT}")
pairs=${PAIRS:-"0.4:0.3 0.8:0.6 0.4:0.1 0.6:0.2 0.2:0.5 0:0"}
alphas=${ALPHAS:-"0 -0.5 1"}
root=$(git -C "$(dirname "${BASH_SOURCE[0]}")" rev-parse --show-toplevel)
bash "$root/bench/build_patched.sh" "$root/bench/warm_start/predict.patch" c72eb52 "$out" rollcd_step_log
# shellcheck source=bench/two_at_a_time.sh
source "$root/bench/two_at_a_time.sh"
for alpha in $alphas; do
  for pair in $pairs; do
    mus=${pair%%:*} mur=${pair##*:}
    log="$out/alpha${alpha}_mus${mus}_mur${mur}.log"
    [[ -f "$log.done" ]] && continue
    ( cd "$root" && RCD_EXP_PREDICT="$alpha" "$out/build/rollcd_step_log" examples/quick.ini "$log" \
        material.mu_s="$mus" material.mu_r="$mur" shear.strain=0.6 && touch "$log.done" ) &
    two_at_a_time_started $!
  done
done
two_at_a_time_finish
for alpha in $alphas; do
  for pair in $pairs; do
    mus=${pair%%:*} mur=${pair##*:}
    echo "alpha $alpha (mu_s, mu_r) = ($mus, $mur): $(tail -n 1 "$out/alpha${alpha}_mus${mus}_mur${mur}.log")"
  done
done
