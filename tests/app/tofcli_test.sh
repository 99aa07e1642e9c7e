#!/usr/bin/env bash
# tofcli as a user meets it: help on every subcommand, reproducible synth output, and clear
# errors with non-zero exit codes. Usage: tofcli_test.sh path/to/tofcli
set -u
CLI="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }

check "tofcli --help" '"$CLI" --help > "$T/help.txt" && grep -q "synth" "$T/help.txt"'
for sub in synth info validate render demo calibrate depth-check forest-bench; do
  check "tofcli $sub --help" '"$CLI" $sub --help > "$T/h.txt" && grep -qi "usage" "$T/h.txt" && grep -q -- "--help" "$T/h.txt"'
done

check "synth writes a recording" '"$CLI" synth -o "$T/a" -n 3 -s 5 -q > /dev/null'
check "same seed, same bytes" '"$CLI" synth -o "$T/b" -n 3 -s 5 -q > /dev/null && diff -r "$T/a" "$T/b"'
check "other seed, other bytes" '"$CLI" synth -o "$T/c" -n 3 -s 6 -q > /dev/null && ! diff -rq "$T/a" "$T/c" > /dev/null'
check "validate a good recording" '"$CLI" validate -q "$T/a" | grep -q "3 of 3 frames readable"'
check "info names the rig" '"$CLI" info "$T/a" | grep -q "176x144"'
check "render a depth picture" '"$CLI" render "$T/a" -f 2 --stream depth -o "$T/d.png" > /dev/null && test -s "$T/d.png"'

check "demo project, then info on it" '"$CLI" demo -q -d "$T/demo" > /dev/null && "$CLI" info "$T/demo" | grep -q "\[calibration\]"'
"$CLI" > /dev/null 2>&1; rc=$?
check "no subcommand: usage error, exit 2" '[ $rc -eq 2 ]'

"$CLI" info "$T/missing" 2> "$T/err.txt"; rc=$?
check "missing recording: exit 1" '[ $rc -eq 1 ]'
check "missing recording: names it" 'grep -q "$T/missing" "$T/err.txt" && grep -q "not found" "$T/err.txt"'

"$CLI" synth -o "$T/a" -n 1 -q 2> "$T/err.txt"; rc=$?
check "no silent overwrite" '[ $rc -eq 1 ] && grep -q "already exists" "$T/err.txt"'

"$CLI" synth -o "$T/x" --board 8by6 -k checkerboard -q 2> "$T/err.txt"; rc=$?
check "bad --board is explained" '[ $rc -ne 0 ] && grep -q -- "--board" "$T/err.txt" && [ ! -e "$T/x" ]'

"$CLI" synth -k checkerboard -n 3 -o "$T/boards" -q > /dev/null
echo keep > "$T/rig.json"
"$CLI" calibrate "$T/boards" -o "$T/rig.json" -q > /dev/null 2> "$T/err.txt"; rc=$?
check "calibrate with too few views: exit 1, says why" '[ $rc -eq 1 ] && grep -q "found in" "$T/err.txt"'
check "calibrate failure keeps the old rig file" '[ "$(cat "$T/rig.json")" = keep ]'
check "depth-check on the true rig prints offsets" '"$CLI" synth -k checkerboard -n 4 -o "$T/b4" -q > /dev/null && "$CLI" depth-check "$T/b4" -q --heatmap "$T/heat.png" -o "$T/rig-corrected.json" | grep -q "RMS" && test -s "$T/heat.png" && grep -q tof_depth_correction "$T/rig-corrected.json"'
check "forest-bench runs and writes .npy" '"$CLI" forest-bench --rows 2000 --test-rows 500 --cols 12 --repeats 1 --out "$T/fb" | grep -q "held-out accuracy" && test -s "$T/fb/train_x.npy"'
check "calibrate needs a recording or --images" '! "$CLI" calibrate -o "$T/x.json" 2> /dev/null'

head -c 100 "$T/a/colour0/000001.png" > "$T/trunc" && mv "$T/trunc" "$T/a/colour0/000001.png"
"$CLI" validate -q "$T/a" > "$T/out.txt"; rc=$?
check "validate finds a truncated image" '[ $rc -ne 0 ] && grep -q "colour0/000001.png" "$T/out.txt" && grep -q "2 of 3" "$T/out.txt"'

exit $fail
