#!/usr/bin/env bash
# proposed_solver.c with the engine's warning flags (-Werror), and the
# harness (candidates + proposed) under AddressSanitizer/UBSan for 30 steps.
set -euo pipefail
cd "$(dirname "$0")/../.."
S=build-conv/snap
F="-D_DEFAULT_SOURCE -D_POSIX_C_SOURCE=200809L -I$S/include -I$S/src -Ibench/convergence"
gcc -std=c17 -O2 -Wall -Wextra -Werror $F -c bench/convergence/proposed_solver.c -o /tmp/conv_proposed.o
echo "proposed_solver.c: -Wall -Wextra -Werror clean"
gcc -std=c17 -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -Wall -Wextra -Wno-override-init $F \
    bench/convergence/harness.c bench/convergence/conv_solver.c bench/convergence/proposed_solver.c \
    build-conv/snap-build/librollcd.a -lm -o /tmp/conv_harness_san
rm -f /tmp/conv_san.csv
nice -n 10 /tmp/conv_harness_san traj build-conv/states/i1e-3.state /tmp/conv_san.csv 30 \
    proposed,nesterov_up,aa5,wall_secant5,heavyball0.95_up --tol 2e-5 --max 3000 --label sanitized
echo "sanitized run: exit status $?"
