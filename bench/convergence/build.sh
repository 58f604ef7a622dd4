#!/usr/bin/env bash
# Builds the convergence programs against a frozen copy of the engine.
# Other engineers edit src/ in this working tree at the same time, so the
# library is built from `git archive` of a fixed commit (default HEAD at the
# time of the study, 9a39554) into build-conv/snap, not from the live tree.
#   bash bench/convergence/build.sh [COMMIT]
set -euo pipefail
cd "$(dirname "$0")/../.."
commit=${1:-9a39554d44d9f5b2df50dff8bee5e9c94a7f336b}
snap=build-conv/snap
if [ ! -f build-conv/snap-build/librollcd.a ]; then
  rm -rf "$snap" && mkdir -p "$snap"
  git archive "$commit" | tar -x -C "$snap"
  nice -n 10 cmake -S "$snap" -B build-conv/snap-build -DCMAKE_BUILD_TYPE=Release >/dev/null
  nice -n 10 cmake --build build-conv/snap-build -j2 --target rollcd
fi
CFLAGS="-std=c17 -O2 -Wall -Wextra -Wno-override-init -D_DEFAULT_SOURCE -D_POSIX_C_SOURCE=200809L"
INC="-I$snap/include -I$snap/src -Ibench/convergence"
LIB="build-conv/snap-build/librollcd.a -lm"
# built under temporary names, then renamed: a running copy keeps its file
gcc $CFLAGS $INC bench/convergence/prep.c $LIB -o build-conv/conv_prep.new
gcc $CFLAGS $INC bench/convergence/harness.c bench/convergence/conv_solver.c bench/convergence/proposed_solver.c \
    $LIB -o build-conv/conv_harness.new
mv build-conv/conv_prep.new build-conv/conv_prep
mv build-conv/conv_harness.new build-conv/conv_harness
echo "built build-conv/conv_prep build-conv/conv_harness"
