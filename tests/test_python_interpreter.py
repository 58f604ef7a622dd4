"""One interpreter, named once (scripts/python.sh): an interpreter that
cannot import numpy and h5py stops the build's configuration and the
scripts with one message that names it and the remedy, instead of an
ImportError deep inside a test or a run."""
import os
import shutil
import stat
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, failures  # noqa: E402

source = os.path.abspath(os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..")))
if not shutil.which("cmake"):
    print("skipped: no cmake")
    sys.exit(77)

work = tempfile.mkdtemp(prefix="rollcd_interpreter_")
# The same Python without its site folders: no numpy, no h5py.
bare = os.path.join(work, "bare-python3")
with open(bare, "w") as file:
    file.write(f"#!/bin/sh\nexec {sys.executable} -I -S \"$@\"\n")
os.chmod(bare, os.stat(bare).st_mode | stat.S_IXUSR)
check(subprocess.run([bare, "-c", "import numpy"], capture_output=True).returncode != 0, "the bare one lacks numpy")

configured = subprocess.run(["cmake", "-S", source, "-B", os.path.join(work, "build"), f"-DROLLCD_PYTHON={bare}"],
                            capture_output=True, text=True)
check(configured.returncode != 0, "configuring with it fails")
text = " ".join(configured.stderr.split())
check(f"ROLLCD_PYTHON ({bare}) cannot import numpy and h5py" in text and "python3-numpy python3-h5py" in text,
      f"the configuration says why and what to do: {configured.stderr[-600:]}")

script = f". '{source}/scripts/python.sh'; rollcd_python_check; echo unreachable"
ran = subprocess.run(["bash", "-c", script], capture_output=True, text=True, env=dict(os.environ, ROLLCD_PYTHON=bare))
check(ran.returncode == 2 and "unreachable" not in ran.stdout, "a script stops with status 2")
check(ran.stderr.count("\n") == 1 and f"{bare} cannot import numpy and h5py" in ran.stderr, f"in one line: {ran.stderr}")
ran = subprocess.run(["bash", "-c", script], capture_output=True, text=True,
                     env=dict(os.environ, ROLLCD_PYTHON=sys.executable))
check(ran.returncode == 0 and "unreachable" in ran.stdout, "this test's own interpreter passes the check")
default = subprocess.run(["bash", "-c", f"unset ROLLCD_PYTHON; . '{source}/scripts/python.sh'; echo $ROLLCD_PYTHON"],
                         capture_output=True, text=True).stdout.strip()
cache = subprocess.run(["cmake", "-L", "-N", os.environ.get("ROLLCD_BUILD_DIR", "")], capture_output=True, text=True)
if os.environ.get("ROLLCD_BUILD_DIR") and "ROLLCD_PYTHON:FILEPATH=" in cache.stdout:
    configured_python = cache.stdout.split("ROLLCD_PYTHON:FILEPATH=")[1].split()[0]
    check(configured_python == sys.executable, f"ctest runs this test with the build's interpreter {configured_python}")
check(default == "/usr/bin/python3", f"scripts/python.sh's default is Debian's interpreter ({default})")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print(f"{len(failures)} failures")
    sys.exit(1)
print("ok: a bare interpreter stops the configuration and the scripts with the remedy")
