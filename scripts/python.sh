# The one Python interpreter of rollcd's scripts, benchmarks, tests and
# Python package, sourced by the scripts; CMakeLists.txt reads its default
# from the ROLLCD_PYTHON line below. Debian's, to which scripts/setup.sh
# adds python3-numpy and python3-h5py: a python3 earlier on PATH (pyenv,
# conda) may lack them. ROLLCD_PYTHON=/path/to/python3 picks another, for
# the scripts and (cmake -DROLLCD_PYTHON=...) the build.
ROLLCD_PYTHON=${ROLLCD_PYTHON:-/usr/bin/python3}
# Stops the calling script with one line when the interpreter cannot
# import numpy and h5py, instead of an ImportError deep inside a run.
rollcd_python_check() {
  if ! "$ROLLCD_PYTHON" -c "import numpy, h5py" 2> /dev/null; then
    echo "$(basename "$0"): $ROLLCD_PYTHON cannot import numpy and h5py: apt-get install python3-numpy" \
      "python3-h5py (scripts/setup.sh does), or set ROLLCD_PYTHON to an interpreter that has them" >&2
    exit 2
  fi
}
