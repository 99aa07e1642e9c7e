#!/usr/bin/env python3
"""scale-test-timeouts.py BUILD_DIR FACTOR: multiplies every CTest TIMEOUT property of a build
tree by FACTOR, for a sanitizer run (ASan + UBSan makes the tests 4 to 10 times slower, TSan 5 to
15). ctest has no timeout multiplier, and --timeout only sets the limit of tests that have none;
the GUI (300 s), tofcli (30 s), kill (180 s) and resource (1800 s) entries have their own. The
generated files are rewritten in place: CTestTestfile.cmake (add_test, written at configure time)
and gtest_discover_tests' *_tests.cmake (written when a test executable is linked), so run it
after the build, right before ctest. A file already scaled is left alone (a marker line)."""
import pathlib
import re
import sys

root, factor = pathlib.Path(sys.argv[1]), float(sys.argv[2])
marker = "# TIMEOUT scaled by scale-test-timeouts.py"
pattern = re.compile(r'(\bTIMEOUT\s+)("?)(\d+(?:\.\d+)?)\2')
changed = 0
for path in list(root.rglob("CTestTestfile.cmake")) + list(root.rglob("*_tests.cmake")):
    text = path.read_text()
    if marker in text:
        continue
    new, n = pattern.subn(lambda m: f"{m.group(1)}{m.group(2)}{int(float(m.group(3)) * factor)}{m.group(2)}", text)
    if n:
        path.write_text(marker + f" x{factor:g}\n" + new)
        changed += n
print(f"scale-test-timeouts: {changed} TIMEOUT properties under {root} multiplied by {factor:g}")
