#!/usr/bin/env bash
# Reproduces every number of bench/convergence/README.md (about 60 minutes
# on the 2-core development VM). Everything runs under nice, one at a time.
#   bash bench/convergence/run_all.sh [prep|curves|traj|long|check|all]
set -euo pipefail
cd "$(dirname "$0")/../.."
. scripts/python.sh
what=${1:-all}
bash bench/convergence/build.sh
H="nice -n 10 ./build-conv/conv_harness"
D=build-conv/states
R=bench/convergence/results
mkdir -p "$D" "$R"

if [ "$what" = prep ] || [ "$what" = all ]; then
  # 1,000 disks, mu_s 0.4, mu_r 0.1, seed 1, settled once, sheared to strain 0.3
  # by the engine itself (tolerance 1e-4, 1000 sweeps) at I = 5e-3 and 1e-3.
  [ -f $D/i5e-3.state ] || nice -n 10 ./build-conv/conv_prep $D/i5e-3.state 1000 0.4 0.1 5e-3 0.3 > $R/prep_i5e-3.txt 2> $R/prep_i5e-3.log
  if [ ! -f $D/i1e-3.state ]; then
    cp $D/i5e-3.state.settled $D/i1e-3.state.settled
    cp $D/i5e-3.state.settled.meta $D/i1e-3.state.settled.meta
    nice -n 10 ./build-conv/conv_prep $D/i1e-3.state 1000 0.4 0.1 1e-3 0.3 > $R/prep_i1e-3.txt 2> $R/prep_i1e-3.log
  fi
fi

CANDS=gs_list,gs_up,gs_down,gs_sym,gs_up_topfirst,gs_shuffle,wall_secant1,wall_secant5,wall_secant20,wall_oracle,aa3,aa5,aa8,aa5_noguard,aa5_up,nesterov,nesterov_up,nesterov_down,nesterov_sym,nesterov_rres,heavyball0.9,heavyball0.95,heavyball0.98,heavyball0.95_up,nesterov_secant5
if [ "$what" = curves ] || [ "$what" = all ]; then
  for I in 5e-3 1e-3; do
    $H curve $D/i$I.state $R/curves_i$I.csv 0,50,100,150,200 $CANDS --max 3000 2> $R/curves_i$I.log
    gzip -9f $R/curves_i$I.csv
  done
fi

if [ "$what" = traj ] || [ "$what" = all ]; then
  for I in 5e-3 1e-3; do
    T=$R/traj_i$I.csv
    rm -f $T
    $H traj $D/i$I.state $T 300 engine --tol 1e-4 --max 1000 --ref-every 30 --label i$I
    $H traj $D/i$I.state $T 300 engine --tol 2e-5 --max 5000 --ref-every 30 --label i$I
    $H traj $D/i$I.state $T 300 gs_list --stop residual --tol 1e-5 --max 5000 --ref-every 30 --label i$I
    $H traj $D/i$I.state $T 300 proposed_nocheck --tol 1e-4 --max 1000 --ref-every 30 --label i$I
    $H traj $D/i$I.state $T 300 proposed --tol 1e-4 --max 1000 --ref-every 30 --label i$I
    $H traj $D/i$I.state $T 300 proposed --tol 2e-5 --max 3000 --ref-every 30 --label i$I
    $H traj $D/i$I.state $T 300 proposed --tol 1e-5 --max 3000 --ref-every 30 --label i$I
    $H traj $D/i$I.state $T 300 nesterov_up --stop residual --tol 1e-5 --max 3000 --ref-every 30 --label i$I
  done 2>&1 | tee $R/traj_summary.txt
fi

if [ "$what" = long ] || [ "$what" = all ]; then
  # The wall ratio over a longer window (2,300 steps, strain ~0.1 at I = 5e-3)
  # from the same sheared state, for the stopping rules that matter.
  T=$R/long_i5e-3.csv
  rm -f $T
  {
    $H traj $D/i5e-3.state $T 2300 engine --tol 1e-4 --max 1000 --label long_i5e-3
    $H traj $D/i5e-3.state $T 2300 proposed --tol 1e-4 --max 1000 --label long_i5e-3
    $H traj $D/i5e-3.state $T 2300 proposed --tol 2e-5 --max 3000 --label long_i5e-3
  } 2>&1 | tee $R/long_summary.txt
fi
if [ "$what" = check ] || [ "$what" = all ]; then
  # The harness's copy of the engine sweep and the proposed solver against
  # their references: the same sweeps and wall forces at every step.
  rm -f /tmp/conv_check.csv
  $H traj $D/i5e-3.state /tmp/conv_check.csv 50 engine,gs_list,nesterov_up,proposed_nocheck --tol 1e-4 --label check \
    | tee $R/check_equivalence.txt
  "$ROLLCD_PYTHON" bench/convergence/check_equivalence.py /tmp/conv_check.csv | tee -a $R/check_equivalence.txt
fi
bash bench/convergence/tables.sh
