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
