#!/usr/bin/env bash
# The main job: set-up, build, and the default run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh build -DCMAKE_BUILD_TYPE=Release
# The command, the library (static and shared), its headers, pkg-config
# file and CMake package, and the Python package go under ROLLCD_PREFIX
# (default /usr/local: on PATH, and on the path of Debian's python3), so
# that `rollcd ...`, `pkg-config rollcd` and `import rollcd` work as the
# README writes them.
prefix=${ROLLCD_PREFIX:-/usr/local}
SUDO=""
if [ "$(id -u)" -ne 0 ] && ! { mkdir -p "$prefix" 2> /dev/null && [ -w "$prefix" ]; }; then SUDO=sudo; fi
$SUDO cmake --install build --prefix "$prefix" > /dev/null
echo "main.sh: rollcd $(./build/rollcd --version | cut -d' ' -f2-) installed in $prefix" \
  "(bin/rollcd, lib/librollcd.*, include/rollcd/, lib/pkgconfig/rollcd.pc, lib/cmake/rollcd/, the Python package)"
# A shear test at the article's inertial number (examples/quasistatic.ini):
# prints mu*, nu, nu*, k and xi0 and writes its run folder, figures
# included, to out/main.
# out/main is this script's own: each run replaces the last one whole.
rm -rf out/main
"$prefix/bin/rollcd" shear examples/quasistatic.ini -o out/main "$@"
