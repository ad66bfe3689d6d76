#!/usr/bin/env python3
"""Name the tests that needed a retry in the last ctest run (--repeat until-pass:N): those that
failed at least once and passed in the end. Reads <build>/Testing/Temporary/LastTest.log, where
ctest writes every attempt of every test as a block "k/n Testing: <name>" ... "Test Passed." or
"Test Failed."; prints one summary line and exits 0 (the ctest exit code stays the run's verdict).

Usage: scripts/ctest-retries.py [build-dir]
"""
import os
import re
import sys

build = sys.argv[1] if len(sys.argv) > 1 else "build"
log = os.path.join(build, "Testing", "Temporary", "LastTest.log")
if not os.path.exists(log):
    print("Tests that needed a retry: unknown (no %s)" % log)
    sys.exit(0)
outcomes = {}
name = None
with open(log, errors="replace") as f:
    for line in f:
        started = re.match(r"^\d+/\d+ Testing: (.+)$", line.rstrip("\n"))
        if started:
            name = started.group(1)
        elif name and line.startswith("Test Passed."):
            outcomes.setdefault(name, []).append(True)
            name = None
        elif name and line.startswith("Test Failed."):
            outcomes.setdefault(name, []).append(False)
            name = None
retried = sorted(n for n, o in outcomes.items() if o[-1] and not all(o))
failed = sorted(n for n, o in outcomes.items() if not o[-1])
print("Tests that needed a retry: %s" % (", ".join(retried) if retried else "none"))
if retried:
    print("(each failed once and passed on its retry: a flake to find and fix)")
if failed:
    print("Tests that failed every attempt: %s" % ", ".join(failed))
