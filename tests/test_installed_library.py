"""The installed library as a user meets it: `cmake --install` of this
build into a fresh prefix, then the C example (examples/c/settled_packing.c:
a settled packing, twenty steps, its force balance) built against that
prefix alone, through pkg-config (shared library, run path included) and
through find_package(rollcd) (rollcd::rollcd and rollcd::rollcd_static),
and run; the installed command and Python package are there too, and
nothing of the build folder is needed to run them: the example finds
librollcd.so by its run path, the Python package by the path recorded at
installation."""
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, failures  # noqa: E402

build = os.environ.get("ROLLCD_BUILD_DIR")
source = os.path.abspath(os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..")))
if not build or not os.path.exists(os.path.join(build, "librollcd.so")):
    print("skipped: no ROLLCD_BUILD_DIR with librollcd.so (a sanitizer or fuzz build, or ROLLCD_LIBRARY=OFF)")
    sys.exit(77)
for tool in ("cmake", "pkg-config", "cc"):
    if not shutil.which(tool):
        print(f"skipped: no {tool}")
        sys.exit(77)


def run(command, **kwargs):
    result = subprocess.run(command, capture_output=True, text=True, **kwargs)
    if result.returncode != 0:
        print("$", " ".join(command), "\n", result.stdout, result.stderr)
    return result


work = tempfile.mkdtemp(prefix="rollcd_install_")
prefix = os.path.join(work, "prefix")
example = os.path.join(source, "examples", "c", "settled_packing.c")
installed = run(["cmake", "--install", build, "--prefix", prefix])
check(installed.returncode == 0, "cmake --install")
for path in ("bin/rollcd", "include/rollcd/all.h", "include/rollcd/version.h", "lib/librollcd.a", "lib/librollcd.so",
             "lib/librollcd.so.0", "lib/pkgconfig/rollcd.pc", "lib/cmake/rollcd/rollcdConfig.cmake"):
    check(os.path.exists(os.path.join(prefix, path)), f"installed {path}")
soname = run(["readelf", "-d", os.path.join(prefix, "lib", "librollcd.so")]) if shutil.which("readelf") else None
if soname:
    check("Library soname: [librollcd.so.0]" in soname.stdout, "librollcd.so has the soname librollcd.so.0")

environment = dict(os.environ, PKG_CONFIG_PATH=os.path.join(prefix, "lib", "pkgconfig"))
environment.pop("LD_LIBRARY_PATH", None)
flags = run(["pkg-config", "--cflags", "--libs", "rollcd"], env=environment)
check(flags.returncode == 0 and "-lrollcd" in flags.stdout, "pkg-config --cflags --libs rollcd")
check(run(["pkg-config", "--modversion", "rollcd"], env=environment).stdout.strip() ==
      run([os.path.join(prefix, "bin", "rollcd"), "--version"]).stdout.split()[1], "pkg-config's version is rollcd's")
program = os.path.join(work, "settled_packing_pkgconfig")
compiled = run(["cc", "-std=c17", "-Wall", "-Wextra", "-Werror", example, "-o", program] + flags.stdout.split(),
               env=environment)
check(compiled.returncode == 0, "the example builds through pkg-config")
if compiled.returncode == 0:
    ran = run([program], env=environment)
    check(ran.returncode == 0 and "force balance: ok" in ran.stdout, "the pkg-config build runs and balances")
    linked = run(["ldd", program]) if shutil.which("ldd") else None
    if linked:
        found = [line.split("=>")[1].split()[0] for line in linked.stdout.splitlines() if "librollcd.so" in line]
        check(len(found) == 1 and os.path.realpath(found[0]).startswith(os.path.realpath(prefix) + os.sep),
              f"the pkg-config build finds librollcd.so in the prefix by its run path ({found})")

user_build = os.path.join(work, "user")
configured = run(["cmake", "-S", os.path.join(source, "tests", "install"), "-B", user_build,
                  f"-DCMAKE_PREFIX_PATH={prefix}", f"-DEXAMPLE={example}", "-DCMAKE_BUILD_TYPE=Release"],
                 env=environment)
check(configured.returncode == 0, "find_package(rollcd) configures")
if configured.returncode == 0:
    built = run(["cmake", "--build", user_build, "-j2"], env=environment)
    check(built.returncode == 0, "the example builds through find_package (shared and static)")
    for name in ("settled_packing_shared", "settled_packing_static"):
        if built.returncode == 0:
            ran = run([os.path.join(user_build, name)], env=environment)
            check(ran.returncode == 0 and "force balance: ok" in ran.stdout, f"{name} runs and balances")

# The Python package, installed beside the library it records.
import glob  # noqa: E402

packages = glob.glob(os.path.join(prefix, "lib", "python3*", "*-packages", "rollcd", "__init__.py"))
check(len(packages) == 1, "the Python package is installed under the prefix")
if packages:
    python_environment = dict(environment, PYTHONPATH=os.path.dirname(os.path.dirname(packages[0])))
    python_environment.pop("ROLLCD_LIBRARY", None)
    imported = run([sys.executable, "-c", "import rollcd; print(rollcd.__version__, rollcd.library_path)"],
                   env=python_environment, cwd=work)
    fields = imported.stdout.split()
    check(imported.returncode == 0 and len(fields) == 2 and
          os.path.realpath(fields[1]).startswith(os.path.realpath(prefix) + os.sep),
          f"the installed package imports and loads the installed library ({imported.stdout.strip()})")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print(f"{len(failures)} failures")
    sys.exit(1)
print("ok: installed, and the example built through pkg-config and find_package ran with its force balance")
