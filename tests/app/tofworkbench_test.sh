#!/usr/bin/env bash
# tofworkbench's command line: help without a display, a clear message when there is none,
# and --demo --screenshot producing a PNG (run under Xvfb by CTest).
# Usage: tofworkbench_test.sh path/to/tofworkbench screenshot-dir
set -u
APP="$1"
OUT="$2"
mkdir -p "$OUT"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }

check "--help works without a display" 'env -u DISPLAY -u WAYLAND_DISPLAY "$APP" --help | grep -q -- "--screenshot"'
env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM "$APP" --demo 2> "$T/err.txt"; rc=$?
check "no display: exit 2 and the Xvfb way" '[ $rc -eq 2 ] && grep -q "xvfb-run" "$T/err.txt"'
check "bad option is refused" '! "$APP" --frame=-3 --demo 2> /dev/null'
TOFWORKBENCH_DEMO_DIR="$T/demo" "$APP" --demo --frame 2 --screenshot "$OUT/tofworkbench_demo.png" > /dev/null
check "--demo --screenshot writes a PNG" 'test -s "$OUT/tofworkbench_demo.png" && head -c 8 "$OUT/tofworkbench_demo.png" | grep -q PNG'
"$APP" "$T/not-a-project" --screenshot "$T/never.png" 2> "$T/err.txt"; rc=$?
check "bad path: non-zero exit, message, no PNG" '[ $rc -ne 0 ] && grep -q "not-a-project" "$T/err.txt" && [ ! -e "$T/never.png" ]'
mkdir "$T/$(printf 'M\xfcnchen')"  # a Latin-1 name: Qt reads it as "M\uFFFDnchen", which is not there
"$APP" "$T/$(printf 'M\xfcnchen')" --screenshot "$T/never.png" 2> "$T/err.txt"; rc=$?
check "a folder named in Latin-1: non-zero exit, says its name is not UTF-8, no PNG" '[ $rc -ne 0 ] && grep -a -q "its name is not UTF-8 text" "$T/err.txt" && grep -a -q convmv "$T/err.txt" && [ ! -e "$T/never.png" ]'
exit $fail
