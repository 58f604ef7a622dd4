#!/usr/bin/env bash
# Two builds of rollcd_bench on the same scene at the same time, one pinned
# to each core, then again with the cores swapped (rounds a and b). The
# VM's speed drifts by 20 % and more from one minute to the next and its
# two cores differ, so two builds are compared only within a round, and a
# change is read from both rounds (docs/PERFORMANCE.md).
#
#   bash bench/paired.sh OUT NAME_A COMMIT_A NAME_B COMMIT_B [BENCH ARGUMENTS...]
#
# Each commit is built once into OUT/build-COMMIT/build (bench/build_patched.sh,
# no patch; "worktree" builds the working tree as it is instead, into
# OUT/build-worktree/build, every time). Writes OUT/NAME-ROUND.csv for both names
# and rounds and prints their rows. The arguments go to both runs, after
# --threads 1; SOLVER_A and SOLVER_B (default coloured-accelerated) pick
# each run's --solver.
set -euo pipefail
usage="usage: paired.sh OUT NAME_A COMMIT_A NAME_B COMMIT_B [BENCH ARGUMENTS...]"
out=$(realpath -m "${1:?$usage}")
name_a=${2:?$usage} commit_a=${3:?$usage} name_b=${4:?$usage} commit_b=${5:?$usage}
shift 5
root=$(git -C "$(dirname "${BASH_SOURCE[0]}")" rev-parse --show-toplevel)
mkdir -p "$out"
build() {
  if [[ "$1" == worktree ]]; then
    cmake -S "$root" -B "$out/build-worktree/build" -DCMAKE_BUILD_TYPE=Release > "$out/cmake-worktree.log"
    cmake --build "$out/build-worktree/build" --target rollcd_bench -j2 >> "$out/cmake-worktree.log"
  else
    bash "$root/bench/build_patched.sh" - "$1" "$out/build-$1" rollcd_bench > "$out/build-$1.log" 2>&1 ||
      { echo "paired.sh: building $1 failed, see $out/build-$1.log" >&2; exit 1; }
  fi
}
build "$commit_a"
build "$commit_b"
run() { # NAME COMMIT SOLVER CORE ROUND
  taskset -c "$4" "$out/build-$2/build/rollcd_bench" --solver "$3" --threads 1 "${@:6}" --csv "$out/$1-$5.csv" \
    > "$out/$1-$5.log" 2>&1
}
# shellcheck source=bench/two_at_a_time.sh
source "$root/bench/two_at_a_time.sh"
solver_a=${SOLVER_A:-coloured-accelerated} solver_b=${SOLVER_B:-coloured-accelerated}
run "$name_a" "$commit_a" "$solver_a" 0 a "$@" & two_at_a_time_started $!
run "$name_b" "$commit_b" "$solver_b" 1 a "$@" & two_at_a_time_started $!
run "$name_a" "$commit_a" "$solver_a" 1 b "$@" & two_at_a_time_started $!
run "$name_b" "$commit_b" "$solver_b" 0 b "$@" & two_at_a_time_started $!
for round in a b; do
  for name in "$name_a" "$name_b"; do
    awk -F, -v run="$name-$round" '/^packing/ { printf "%-24s %-6s sweeps/step %8s updates/s median %s, solver s/step min %s\n", run, $2, $9, $10, $12 }' \
      "$out/$name-$round.csv"
  done
done
