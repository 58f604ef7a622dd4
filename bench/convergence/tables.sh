#!/usr/bin/env bash
# Builds the README's tables from the raw CSVs in results/ (after run_all.sh).
set -euo pipefail
cd "$(dirname "$0")"
./aggregate_curves.py results/curves_i5e-3.csv.gz results/curves_i1e-3.csv.gz > results/curves_aggregate.csv
./aggregate_curves.py results/curves_i5e-3.csv.gz results/curves_i1e-3.csv.gz --markdown > results/curves_aggregate.md
for I in 5e-3 1e-3; do
  ./analyze_curves.py results/curves_i$I.csv.gz > results/curves_i$I.summary.csv
done
if ls results/traj_i*.csv > /dev/null 2>&1; then
  for f in results/traj_i*.csv; do ./analyze_traj.py "$f"; done | awk 'NR == 1 || !/^state,/' > results/traj_table.csv
  for f in results/traj_i*.csv; do ./analyze_traj.py "$f" --markdown; done | awk 'NR <= 2 || !/^\| state|^\|---/' > results/traj_table.md
fi
if [ -f results/long_i5e-3.csv ]; then
  ./analyze_traj.py results/long_i5e-3.csv > results/long_table.csv
  ./analyze_traj.py results/long_i5e-3.csv --markdown > results/long_table.md
fi
echo "tables in results/"
