#!/usr/bin/env bash
# The main job: set-up, build, and the default run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh build -DCMAKE_BUILD_TYPE=Release
./build/rollcd demo "$@"
