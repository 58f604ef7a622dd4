#!/usr/bin/env bash
# Would Anderson acceleration of the sweep map need fewer sweeps than the
# engine's Nesterov momentum? anderson.patch (an experiment, not in the
# engine) replaces the accelerated variant's momentum step by an Anderson
# (type II) step over the last m sweeps' input-output pairs, the impulses
# weighted as in the stopping rule (torques divided by the lever), the
# result projected onto each contact's cone and applied to the bodies;
# the history is cleared at each solve's start and whenever a sweep changed
# the impulses more than RESTART times the one before (1.05: the engine's
# restart margin; 1e300: never). m from RCD_EXP_ANDERSON (0: the engine,
# bit for bit), RESTART from RCD_EXP_AA_RESTART, the relative Tikhonov
# term of the small least-squares problem from RCD_EXP_AA_REGULAR (1e-10).
# Results: docs/PERFORMANCE.md, 2026-12-23, "Anderson acceleration".
#
#   bash bench/anderson/run.sh OUT
#
# Builds the patched rollcd_step_log (bench/build_patched.sh, on the
# commit the patch was made on), then runs the quick test to gamma = 0.1
# (one trajectory each) at each pair of PAIRS and each variant of
# VARIANTS (m:RESTART), two runs at a time, and prints each log's summary
# line. About 10 minutes on 2 cores.
set -euo pipefail
out=$(realpath -m "${1:?usage: run.sh OUT}")
pairs=${PAIRS:-"0.4:0.3 0.4:0.1 0.8:0.6"}
variants=${VARIANTS:-"0:1.05 5:1.05 5:1e300"}
root=$(git -C "$(dirname "${BASH_SOURCE[0]}")" rev-parse --show-toplevel)
bash "$root/bench/build_patched.sh" "$root/bench/anderson/anderson.patch" f3750ab "$out" rollcd_step_log
# shellcheck source=bench/two_at_a_time.sh
source "$root/bench/two_at_a_time.sh"
for variant in $variants; do
  depth=${variant%%:*} restart=${variant##*:}
  for pair in $pairs; do
    mus=${pair%%:*} mur=${pair##*:}
    log="$out/m${depth}_restart${restart}_mus${mus}_mur${mur}.log"
    [[ -f "$log.done" ]] && continue
    ( cd "$root" && RCD_EXP_ANDERSON="$depth" RCD_EXP_AA_RESTART="$restart" \
        /usr/bin/time -f "%e s" -o "$log.time" "$out/build/rollcd_step_log" examples/quick.ini "$log" \
        material.mu_s="$mus" material.mu_r="$mur" shear.strain=0.1 && touch "$log.done" ) &
    two_at_a_time_started $!
  done
done
two_at_a_time_finish
for variant in $variants; do
  depth=${variant%%:*} restart=${variant##*:}
  for pair in $pairs; do
    mus=${pair%%:*} mur=${pair##*:}
    log="$out/m${depth}_restart${restart}_mus${mus}_mur${mur}.log"
    echo "m $depth, restart $restart, (mu_s, mu_r) = ($mus, $mur): $(tail -n 1 "$log") in $(cat "$log.time")"
  done
done
