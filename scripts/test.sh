#!/usr/bin/env bash
# The whole test suite: set-up, then the release build's tests and the same
# tests built with AddressSanitizer and UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)
bash scripts/build.sh build -DCMAKE_BUILD_TYPE=Release
ctest --test-dir build --output-on-failure -j"$jobs"
if [ "${ROLLCD_SKIP_SANITIZE:-0}" != 1 ]; then
  bash scripts/build.sh build-sanitize -DCMAKE_BUILD_TYPE=Debug -DROLLCD_SANITIZE=ON
  ctest --test-dir build-sanitize --output-on-failure -j"$jobs"
fi
