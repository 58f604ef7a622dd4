#!/usr/bin/env bash
# Would the coloured-accelerated variant need fewer sweeps, one thread, if
# its groups of four followed the height order instead of the colours?
# lanes.patch (an experiment, not in the engine) replaces the colouring,
# when RCD_EXP_LANES=N is above 0, by four column lanes: each contact (the
# top wall's aside, still in the serial phase) goes to one of four columns
# of the box by the x of its disk j, each column's contacts in the height
# order of the accelerated variant, and the wide kernel's blocks of eight
# groups (32 contacts on disjoint bodies) are filled lane by lane with the
# first of the next N untaken contacts of the lane's column whose bodies
# the block has not taken, or a pad. One thread only (the blocks form one
# colour). RCD_EXP_LANES=0 is the engine, bit for bit. Results:
# docs/PERFORMANCE.md, 2026-12-23, "column lanes".
#
#   bash bench/lanes/run.sh OUT
#
# Builds the patched rollcd_step_log and rollcd_bench (bench/build_patched.sh,
# on the commit the patch was made on), runs the quick test to gamma = 0.1
# (one trajectory each) at each pair of PAIRS with the colour order and N in
# 0 and WINDOW (default 32), two runs at a time, then the bench's packing_1k
# and packing_10k scenes with each, alternated, alone, and prints the
# summaries. About 8 minutes on 2 cores.
set -euo pipefail
out=$(realpath -m "${1:?usage: run.sh OUT}")
pairs=${PAIRS:-"0.4:0.3 0.4:0.1 0.8:0.6 0.2:0.5"}
window=${WINDOW:-32}
root=$(git -C "$(dirname "${BASH_SOURCE[0]}")" rev-parse --show-toplevel)
# build_patched.sh removes its sources after one target: one folder each.
bash "$root/bench/build_patched.sh" "$root/bench/lanes/lanes.patch" 2c02b2f "$out/step" rollcd_step_log
bash "$root/bench/build_patched.sh" "$root/bench/lanes/lanes.patch" 2c02b2f "$out/bench" rollcd_bench
# shellcheck source=bench/two_at_a_time.sh
source "$root/bench/two_at_a_time.sh"
for n in 0 "$window"; do
  for pair in $pairs; do
    mus=${pair%%:*} mur=${pair##*:}
    log="$out/lanes${n}_mus${mus}_mur${mur}.log"
    [[ -f "$log.done" ]] && continue
    ( cd "$root" && RCD_EXP_LANES="$n" "$out/step/build/rollcd_step_log" examples/quick.ini "$log" \
        material.mu_s="$mus" material.mu_r="$mur" shear.strain=0.1 solver.variant=coloured-accelerated \
        solver.threads=1 && touch "$log.done" ) &
    two_at_a_time_started $!
  done
done
two_at_a_time_finish
for n in 0 "$window"; do
  for pair in $pairs; do
    mus=${pair%%:*} mur=${pair##*:}
    echo "lanes $n, (mu_s, mu_r) = ($mus, $mur): $(tail -n 1 "$out/lanes${n}_mus${mus}_mur${mur}.log")"
  done
done
for scene in packing_1k packing_10k; do
  repeat=5; [[ $scene == packing_10k ]] && repeat=3
  for round in a b; do
    for n in 0 "$window"; do
      RCD_EXP_LANES="$n" "$out/bench/build/rollcd_bench" --scene "$scene" --repeat "$repeat" --steps 10 \
        --solver coloured-accelerated --threads 1 --csv "$out/bench-$scene-lanes$n-$round.csv" | \
        sed "s/^/lanes $n, round $round: /"
    done
  done
done
