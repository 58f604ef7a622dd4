"""The bookkeeping every standalone Python test shares: a check records a
failed condition, prints it to stderr and the test goes on, so that one run
reports all that is wrong; the test's exit status comes from `failures`.
Not a test itself (ctest runs tests/test_*.py only)."""
import sys

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what, file=sys.stderr)
    return condition


def check_refused(result, needle, what):
    """A script's refusal of bad input: exit status 2 and one line on stderr
    that names the offending thing."""
    return check(result.returncode == 2 and needle in result.stderr and result.stderr.count("\n") == 1,
                 f"{what}: one line naming {needle!r}, exit 2, got {result.returncode}: {result.stderr!r}")


def finish(name, work, report=""):
    """The test's exit status: on failure print the report and keep the work
    folder for a look; else remove it."""
    import shutil
    if failures:
        print(report)
        print(f"{len(failures)} checks failed (work folder kept: {work})", file=sys.stderr)
        return 1
    shutil.rmtree(work, ignore_errors=True)
    print(f"{name}: all checks passed")
    return 0


def write_file(path, text):
    """A test's input file, its folders made as needed."""
    import os
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)
