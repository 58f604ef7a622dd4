#!/usr/bin/env bash
# The quasi-static benchmark (docs/PERFORMANCE.md, "Quasi-static shear"):
# steady shear at I = 1e-4 at 1,000 and 7,500 disks, a step split into its
# stages, and one article case projected from it.
#
#   bash bench/quasistatic/run.sh [BUILD [STATES [OUT.csv]]]
#
# BUILD (default build) holds rollcd_bench_quasistatic. STATES (default
# /tmp/rollcd-quasistatic) keeps the prepared states: each is made once by
# `rollcd_bench_quasistatic prepare` (1,000 disks: about 1.5 min; 7,500:
# about 25 min, settling included and timed) and reused while the engine's
# state format stays. Then, alone on the machine: 1,000 disks on one
# thread, 10 windows of 5,000 steps; 7,500 disks on one and on two threads,
# 4 windows of 2,000 steps each. Every run starts from the same state, so
# the windows of two runs see the same flow only while their bits agree.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
states=${2:-/tmp/rollcd-quasistatic}
out=${3:-/dev/stdout}
bench=$build/rollcd_bench_quasistatic
mkdir -p "$states"
for n in 1000 7500; do
  if [ ! -s "$states/state-$n" ]; then
    echo "run.sh: preparing $n disks in $states/state-$n" >&2
    "$bench" prepare --disks "$n" -o "$states/state-$n" >&2
  fi
done
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
echo "# $(git rev-parse --short HEAD), $(nproc) cores, $(uname -m), $(date -u +%Y-%m-%d)" > "$tmp"
{
  "$bench" measure --state "$states/state-1000" --steps 5000 --windows 10 --threads 1 --label 1k-1thread
  "$bench" measure --state "$states/state-7500" --steps 2000 --windows 4 --threads 1 --label 7.5k-1thread | tail -n +2
  "$bench" measure --state "$states/state-7500" --steps 2000 --windows 4 --threads 2 --label 7.5k-2threads | tail -n +2
} >> "$tmp"
if [ "$out" = /dev/stdout ]; then cat "$tmp"; else cp "$tmp" "$out.partial" && mv "$out.partial" "$out"; fi
