#!/usr/bin/env bash
# The tolerance question of run.sh at the study's own size: a finished case
# of the reduced study (1,000 disks, gamma = 2, results/estrada2008-reduced)
# run again from the same seed and every other key the same, at a tighter
# NLGS tolerance and sweep limit. The study's run is the loose member of the
# pair; the tight run settles with the study's sweep limit
# (sample.settle_max_sweeps, which needs a rollcd from 8f810ee on), so
# both shear the same packing. A run takes 1.4 h of one core at (0.4, 0.5)
# (3.5 times the study's case), and may outlast a session, so it resumes
# from its checkpoint: commit OUT/NAME.part's
# resume files (config.ini, checkpoint.h5, timeseries.csv.partial) and run
# this again.
#
#   bash bench/tolerance/run-study.sh OUT [ROLLCD]
#
# CASES (default mus0.40_mur0.50_r0) names study cases, TIGHT the tight
# tolerance and its sweep limit (default 2e-5:5000, as run.sh). Folders are
# named as run.sh's, so bench/tolerance/summarise.py OUT pairs them.
#
# With DT set (for instance DT=0.02) the pair is one of time steps instead:
# the case again at the study's tolerance and time step DT, settled at the
# study's step (sample.settle_time_step, from e5a0a2b on), in folders
# named ..._dtDT_seedS and ..._dt0.01_seedS for the study's member.
set -euo pipefail
out=${1:?usage: run-study.sh OUT [ROLLCD]}
rollcd=${2:-./build/rollcd}
cases=${CASES:-mus0.40_mur0.50_r0}
tight=${TIGHT:-2e-5:5000}
study=results/estrada2008-reduced/cases
mkdir -p "$out"
value() { sed -n "s/^$1 = //p" "$2" | head -1; }
for case in $cases; do
  config=$study/$case/config.ini
  [[ -f $study/$case/summary.json ]] || { echo "run-study.sh: $study/$case is not a finished case" >&2; exit 2; }
  stem="mus$(value mu_s "$config")_mur$(value mu_r "$config")"
  seed=$(value seed "$config")
  if [[ -n ${DT:-} ]]; then
    loose="${stem}_dt$(value time_step "$config")_seed$seed"
    name="${stem}_dt${DT}_seed$seed"
    change=(--set solver.time_step="$DT" --set sample.settle_time_step="$(value time_step "$config")")
  else
    loose="${stem}_tol$(value tolerance "$config")_seed$seed"
    name="${stem}_tol${tight%%:*}_seed$seed"
    # Settling with the study's own sweep limit, so that both members of
    # the pair shear the same packing (settling uses the solver's limit
    # unless sample.settle_max_sweeps is set).
    change=(--set solver.tolerance="${tight%%:*}" --set solver.max_sweeps="${tight##*:}"
            --set sample.settle_max_sweeps="$(value max_sweeps "$config")")
  fi
  mkdir -p "$out/$loose"
  cp "$study/$case/summary.json" "$study/$case/config.ini" "$out/$loose/"
  [[ -f "$out/$name/summary.json" ]] && continue
  if [[ -f "$out/$name.part/checkpoint.h5" ]]; then
    "$rollcd" resume "$out/$name.part" >> "$out/$name.log" 2>&1
  else
    rm -rf "$out/$name.part"
    "$rollcd" shear "$config" "${change[@]}" -o "$out/$name.part" > "$out/$name.log" 2>&1
  fi
  mv "$out/$name.part" "$out/$name"
  echo "$name: $(grep -h 'steady state' "$out/$name.log")"
done
