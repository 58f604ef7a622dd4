#!/usr/bin/env bash
# The main job: set-up, build, and the default run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh build -DCMAKE_BUILD_TYPE=Release
# A shear test at the article's inertial number (examples/quasistatic.ini):
# prints mu*, nu, nu*, k and xi0 and writes its run folder, figures
# included, to out/main.
# out/main is this script's own: each run replaces the last one whole.
rm -rf out/main
./build/rollcd shear examples/quasistatic.ini -o out/main "$@"
