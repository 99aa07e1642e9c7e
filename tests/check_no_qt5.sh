#!/usr/bin/env bash
# Fails if any of the given binaries links a Qt5 library (two Qt majors in one process break;
# see ../shared/docs/platform.md).
set -u
bad=0
for b in "$@"; do
  if ldd "$b" | grep -q 'libQt5'; then
    echo "FAIL: $b links Qt5:"; ldd "$b" | grep 'libQt5'; bad=1
  else
    echo "ok: $(basename "$b") links no Qt5"
  fi
done
exit $bad
