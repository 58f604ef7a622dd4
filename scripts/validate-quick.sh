#!/usr/bin/env bash
# Preliminary physics checks on small, fast shear tests (not the default
# test suite): one shear test per (mu_s, mu_r) pair, then a table of the
# steady-state values. Usage: scripts/validate-quick.sh [OUT_DIR [--set key=value]...]
# Settings: 300 disks, I = 5e-3, strain 1 (examples/quick.ini), pairs below;
# the --set overrides apply to every run (e.g. --set shear.inertial_number=1e-3).
# JOBS=N runs N pairs at a time (default 1).
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/python.sh
out=${1:-out/validate-quick}
[ $# -gt 0 ] && shift
overrides=("$@")
jobs=${JOBS:-1}
pairs=("0 0" "0.2 0" "0.4 0" "0.8 0" "0.4 0.1" "0.4 0.3")
bash scripts/build.sh build -DCMAKE_BUILD_TYPE=Release > /dev/null
mkdir -p "$out"
run_pair() {
  local dir="$out/mus_$1-mur_$2"
  [ -f "$dir/summary.json" ] || ./build/rollcd shear examples/quick.ini --set material.mu_s="$1" \
      --set material.mu_r="$2" "${overrides[@]}" -o "$dir" > "$dir.log" 2>&1
}
for pair in "${pairs[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  run_pair $pair &
done
wait || true
"$ROLLCD_PYTHON" - "$out" <<'PY'
import glob, json, sys
print("| mu_s | mu_r | mu* | mu*_wall | nu | nu* | k | z | largest overlap/<d> | steps at sweep limit | wall contacts sliding / rolling |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
def f(value, form):
    return "n/a" if value is None else format(value, form)
for path in sorted(glob.glob(sys.argv[1] + "/*/summary.json")):
    s = json.load(open(path))
    print(f"| {s['mu_s']:g} | {s['mu_r']:g} | {f(s['mu_star'], '.3f')} ± {f(s['mu_star_error'], '.3f')} | "
          f"{f(s['mu_star_wall'], '.3f')} | {f(s['nu'], '.3f')} | {f(s['nu_star'], '.3f')} | {f(s['k'], '.2f')} | "
          f"{f(s['z'], '.2f')} | {f(s['max_overlap'], '.2g')} | {s['nonconverged_steps']}/{s['steps']} | "
          f"{f(s.get('wall_sliding_fraction'), '.2%')} / {f(s.get('wall_rolling_fraction'), '.2%')} |")
PY
