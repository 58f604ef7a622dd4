#!/usr/bin/env bash
# One configuration's readings over seeds under several settings, paired
# seed by seed: each setting is LABEL=KEY=VALUE[,KEY=VALUE...] (no spaces),
# run with every seed 1..N, one run at a time; compare.py makes the table.
# A run whose summary.json exists is skipped, so an interrupted set resumes.
#
#   bash bench/readings/seeds.sh ROLLCD CONFIG OUT_DIR N LABEL=KEY=VALUE,... [LABEL=...]...
#   /usr/bin/python3 bench/readings/compare.py OUT_DIR BASE_LABEL OTHER_LABEL
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ $# -lt 5 ]; then
  echo "usage: seeds.sh ROLLCD CONFIG OUT_DIR N LABEL=KEY=VALUE,... [LABEL=...]..." >&2
  exit 2
fi
rollcd=$1 config=$2 out=$3 seeds=$4
shift 4
mkdir -p "$out"
for seed in $(seq 1 "$seeds"); do
  for setting in "$@"; do
    label=${setting%%=*} sets=${setting#*=}
    case $label in ''|*[!A-Za-z0-9_.-]*) echo "seeds.sh: bad label in '$setting'" >&2; exit 2;; esac
    dir=$out/s$seed-$label
    [ -f "$dir/summary.json" ] && continue
    args=(--set sample.seed="$seed")
    IFS=, read -ra pairs <<< "$sets"
    for pair in "${pairs[@]}"; do [ -n "$pair" ] && args+=(--set "$pair"); done
    rm -rf "$dir"
    "$rollcd" shear "$config" "${args[@]}" --quiet -o "$dir" > "$dir.log" 2>&1
  done
done
