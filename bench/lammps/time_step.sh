#!/usr/bin/env bash
# rollcd's side of the LAMMPS comparison (README.md here) at other time
# steps: the same shear test (1,000 disks, (0.4, 0.3), I = 1e-3, strain 1)
# for each seed of SEEDS and each time step of STEPS, settled at the
# default's 0.01 (sample.settle_time_step), so that a seed's runs shear one
# packing; VARIANT (default: accelerated, the default variant when the
# results were taken, before e57701b) and one thread. Two runs
# at a time, one per core, each core's runs one after the other, the long
# ones first. Then prints one line a run from its summary.json. Results:
# README.md here, "The time step".
#
#   SEEDS="1 2 3 4 5" STEPS="0.01 0.05" bash bench/lammps/time_step.sh OUT [ROLLCD]
set -euo pipefail
. "$(dirname "$0")/../../scripts/python.sh"
out=$(realpath -m "${1:?usage: time_step.sh OUT [ROLLCD]}")
rollcd=$(realpath "${2:-./build/rollcd}")
read -ra seeds <<< "${SEEDS:-1 2 3 4 5}"
read -ra steps <<< "${STEPS:-0.01 0.05}"
variant=${VARIANT:-accelerated}
mkdir -p "$out"
options=(--set sample.n_particles=1000 --set material.mu_s=0.4 --set material.mu_r=0.3
         --set shear.inertial_number=1e-3 --set shear.strain=1 --set sample.settle_time_step=0.01)
options+=(--set solver.variant="$variant" --set solver.threads=1)
# The accelerated runs keep the folder names of the results they reproduce.
name() { if [[ $variant == accelerated ]]; then echo "default_seed$1_dt$2"; else echo "${variant}_seed$1_dt$2"; fi; }
run() { # core seed step
  local n; n=$(name "$2" "$3")
  [[ -f "$out/$n/summary.json" ]] && return 0
  taskset -c "$1" "$rollcd" shear "${options[@]}" --set sample.seed="$2" --set solver.time_step="$3" \
    -o "$out/$n" > "$out/$n.log" 2>&1
}
jobs=()
for step in "${steps[@]}"; do for seed in "${seeds[@]}"; do jobs+=("$seed $step"); done; done
core_jobs() { # core: every other job, starting at core
  for ((k = $1; k < ${#jobs[@]}; k += 2)); do read -r seed step <<< "${jobs[k]}"; run "$1" "$seed" "$step"; done
}
core_jobs 0 & first=$!
core_jobs 1 & second=$!
wait "$first"; wait "$second"
for step in "${steps[@]}"; do
  for seed in "${seeds[@]}"; do
    "$ROLLCD_PYTHON" - "$out/$(name "$seed" "$step")/summary.json" "$seed" "$step" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"seed {sys.argv[2]} dt {sys.argv[3]}: mu* {s['mu_star']:.4f} +- {s['mu_star_error']:.4f}, "
      f"nu {s['nu']:.4f}, z {s['z']:.3f}, steps {s['steps']}, sweeps/step {s['sweeps_mean']:.1f}, "
      f"not converged {s['nonconverged_steps']}, largest overlap {s['max_overlap']:.2e} <d>, "
      f"shear {s['shear_wall_time_s']:.1f} s, settling {s['settle_wall_time_s']:.1f} s")
PY
  done
done
