#!/usr/bin/env bash
# Bounded fuzzing of rollcd's readers (docs/ROBUSTNESS.md).
#
#   scripts/fuzz.sh [SECONDS] [NAME...]
#
# Builds every libFuzzer harness fuzz/fuzz_NAME.c (clang, AddressSanitizer,
# UndefinedBehaviorSanitizer) in build-fuzz (ROLLCD_FUZZ_BUILD overrides),
# runs each named one (default: all) for SECONDS (default 60) from its
# committed corpus fuzz/corpus/NAME/ (and the dictionary fuzz/NAME.dict if
# there is one), then minimises the old corpus plus what the run found with
# -merge=1 and writes the result back into fuzz/corpus/NAME/ for committing.
# ROLLCD_FUZZ_KEEP_CORPUS=1 leaves the corpus as it was. A crash stops the
# script with libFuzzer's report; the input is left as build-fuzz/crash-*.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
build=${ROLLCD_FUZZ_BUILD:-build-fuzz}
jobs=$(nproc)

names=("$@")
if [ ${#names[@]} -eq 0 ]; then
  for source in fuzz/fuzz_*.c; do
    name=$(basename "$source" .c)
    names+=("${name#fuzz_}")
  done
fi

cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=Debug -DROLLCD_FUZZ=ON >/dev/null
targets=()
for name in "${names[@]}"; do targets+=("fuzz_$name"); done
cmake --build "$build" -j"$jobs" --target "${targets[@]}"

for name in "${names[@]}"; do
  corpus=fuzz/corpus/$name
  mkdir -p "$corpus"
  scratch=$(mktemp -d)
  merged=$(mktemp -d)
  options=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1
           -artifact_prefix="$build/")
  [ -f "fuzz/$name.dict" ] && options+=(-dict="fuzz/$name.dict")
  echo "fuzz.sh: $name for $seconds s from $(find "$corpus" -type f | wc -l) corpus files"
  # New inputs go to the scratch folder (the first); the corpus is read only.
  "$build/fuzz_$name" "${options[@]}" "$scratch" "$corpus"
  if [ "${ROLLCD_FUZZ_KEEP_CORPUS:-0}" != 1 ]; then
    "$build/fuzz_$name" -merge=1 -timeout=10 -rss_limit_mb=2048 -max_len=4096 "$merged" "$corpus" "$scratch"
    find "$corpus" -type f -delete
    cp "$merged"/* "$corpus"/
    echo "fuzz.sh: $name corpus now $(find "$corpus" -type f | wc -l) files," \
         "$(du -sk "$corpus" | cut -f1) KiB"
  fi
  rm -rf "$scratch" "$merged"
done
