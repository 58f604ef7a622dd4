#!/usr/bin/env bash
# Two builds of the quasi-static benchmark side by side, in one run, on the
# same prepared states (bench/quasistatic/run.sh makes them): each run
# twice, alternating base and new, so that drifts of the machine fall on
# both. Where the two builds have the same bits (tests/test_golden.c) their
# windows see the same flow, window by window.
#
#   bash bench/quasistatic/paired.sh BASE_BUILD NEW_BUILD [STATES [OUT.csv]]
set -euo pipefail
cd "$(dirname "$0")/../.."
base=$1 new=$2
states=${3:-/tmp/rollcd-quasistatic}
out=${4:-/dev/stdout}
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
echo "# base $base ($("$base/rollcd" --version)), new $new ($("$new/rollcd" --version)), $(nproc) cores, $(date -u +%Y-%m-%d)" > "$tmp"
first=1
for run in "1000 5000 10 1 1k-1thread" "7500 2000 4 1 7.5k-1thread" "7500 2000 4 2 7.5k-2threads"; do
  read -r n steps windows threads label <<< "$run"
  for round in 1 2; do
    for side in base new; do
      build=$base
      [ "$side" = new ] && build=$new
      "$build/rollcd_bench_quasistatic" measure --state "$states/state-$n" --steps "$steps" --windows "$windows" \
        --threads "$threads" --label "$side-$label-r$round" | if [ $first = 1 ]; then cat; else tail -n +2; fi >> "$tmp"
      first=0
    done
  done
done
if [ "$out" = /dev/stdout ]; then cat "$tmp"; else cp "$tmp" "$out.partial" && mv "$out.partial" "$out"; fi
