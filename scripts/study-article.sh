#!/usr/bin/env bash
# The reduced article study (examples/study_article.ini, 221 cases, about 20
# hours on 2 cores), run a piece at a time across sessions on machines that
# keep nothing between them. Not part of the test suite.
#
#   bash scripts/study-article.sh [--hours H] [-j N]
#
# - The engine is pinned: results/estrada2008-reduced/ENGINE names one
#   commit, checked out (git worktree) and built in build-study/, so that
#   the whole map comes from one engine whatever main has become. The study
#   file is that commit's examples/study_article.ini.
# - Finished cases committed under results/estrada2008-reduced/cases/ are
#   copied into out/article/cases/ first; the sweep never reruns a case with
#   a summary.json, so it goes on with the next ones (coarse grid first).
# - After H hours (default: no limit) the sweep is stopped with SIGTERM;
#   the cases still running are lost (their checkpoints are not kept).
# - Every finished case's small files (case.ini, config.ini, summary.json,
#   timeseries.csv, log.txt: about 45 kB) are copied back into
#   results/estrada2008-reduced/cases/, and the table of all finished cases
#   into results/estrada2008-reduced/study.csv: commit that folder.
set -euo pipefail
cd "$(dirname "$0")/.."
hours=""
jobs=$(nproc)
while [ $# -gt 0 ]; do
  case $1 in
    --hours) hours=$2; shift 2 ;;
    -j) jobs=$2; shift 2 ;;
    *) echo "study-article.sh: unknown option '$1' (usage: --hours H, -j N)" >&2; exit 2 ;;
  esac
done
results=results/estrada2008-reduced
engine=$(tr -d ' \n' < "$results/ENGINE")
source_dir=build-study/src
if [ ! -d "$source_dir" ]; then
  git worktree prune
  git worktree add --detach "$source_dir" "$engine" > /dev/null
fi
if [ "$(git -C "$source_dir" rev-parse HEAD)" != "$(git rev-parse "$engine^{commit}")" ]; then
  echo "study-article.sh: $source_dir is not at the pinned engine $engine: remove build-study/" >&2
  exit 2
fi
bash scripts/setup.sh
cmake -S "$source_dir" -B build-study/build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build-study/build -j"$(nproc)" --target rollcd_cli > /dev/null
rollcd=build-study/build/rollcd
case "$($rollcd --version)" in
  *"($(git -C "$source_dir" rev-parse --short=12 HEAD))") ;;
  *) echo "study-article.sh: $rollcd is not the pinned engine: $($rollcd --version)" >&2; exit 2 ;;
esac
study=$source_dir/examples/study_article.ini
out=out/article
echo "study-article.sh: $($rollcd --version), $study -> $out, -j $jobs${hours:+, at most $hours h}"

mkdir -p "$out/cases" "$results/cases"
for dir in "$results"/cases/*/; do
  [ -d "$dir" ] || continue
  name=$(basename "$dir")
  [ -f "$out/cases/$name/summary.json" ] && continue
  rm -rf "$out/cases/$name"
  cp -r "$dir" "$out/cases/$name"
done

status=0
if [ -n "$hours" ]; then
  timeout --signal=TERM --kill-after=120 "${hours}h" "$rollcd" sweep "$study" -o "$out" -j "$jobs" || status=$?
else
  "$rollcd" sweep "$study" -o "$out" -j "$jobs" || status=$?
fi
echo "study-article.sh: the sweep ended with status $status"

for dir in "$out"/cases/*/; do
  name=$(basename "$dir")
  [ -f "$dir/summary.json" ] || continue
  mkdir -p "$results/cases/$name"
  for file in case.ini config.ini summary.json timeseries.csv log.txt; do
    [ -f "$dir/$file" ] && cp "$dir/$file" "$results/cases/$name/$file"
  done
done
"$rollcd" sweep "$study" -o "$out" --collect > /dev/null || true
cp "$out/study.csv" "$results/study.csv"
echo "study-article.sh: $(ls "$results/cases" | wc -l) of 221 cases finished; table in $results/study.csv," \
  "figures in $out/figures/"
