#!/usr/bin/env bash
# tofcli sweep: one forest per setting on a small synthetic recording; the table printed and written
# as CSV and JSON, the plot as SVG (valid XML) and PNG, for one and two parameters; clear errors,
# exit 1 and nothing written for no held-out frames, a bad parameter name and a bad value; Ctrl+C
# keeps the settings finished.
# Usage: tofcli_sweep_test.sh path/to/tofcli
set -u
CLI="$1"
PY=/usr/bin/python3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
. "$(dirname "$0")/tofcli_checks.sh"  # check NAME COMMANDS; --list, --record DIR, --result DIR NAME
FAST=(--features texture-0.1 --pool 60 --candidates 30 --depth 6 -q)

check "tofcli sweep --help lists the parameters" '"$CLI" sweep --help > "$T/h.txt" && grep -q -- "--hold-out-every" "$T/h.txt" && grep -q "  max-depth: maximum depth" "$T/h.txt" && grep -q "  neighbourhood: " "$T/h.txt"'
check "tofcli --help lists sweep" '"$CLI" --help | grep -E -q "^  sweep +Train one forest per parameter setting"'

"$CLI" synth -k object-mix -n 6 -s 9 -o "$T/mix" -q > /dev/null

"$CLI" sweep "$T/mix" --param trees=1,2 "${FAST[@]}" --csv "$T/none.csv" > "$T/out.txt" 2> "$T/err.txt"; rc=$?
check "a recording without --hold-out-every: exit 1, says so and offers it" '[ $rc -eq 1 ] && grep -q "no held-out frames" "$T/err.txt" && grep -q -- "--hold-out-every N" "$T/err.txt" && [ ! -e "$T/none.csv" ]'

"$CLI" sweep "$T/mix" --param trees=1,2,4 --hold-out-every 3 "${FAST[@]}" --csv "$T/t.csv" --json "$T/t.json" --svg "$T/t.svg" --png "$T/t.png" > "$T/out.txt" 2> "$T/err.txt"; rc=$?
check "one parameter: exit 0" '[ $rc -eq 0 ] || { cat "$T/err.txt"; false; }'
check "the plan and a row per setting are printed" 'grep -q "sweep of trees: 3 setting(s), 6 labelled frame(s), 2 held out (every 3rd labelled frame)" "$T/out.txt" && [ $(grep -E -c "^ +[124] +[01]\.[0-9]{3} " "$T/out.txt") -eq 3 ] && grep -q "the whole sweep about" "$T/out.txt" && grep -q "best class average" "$T/out.txt"'
check "CSV: a header and a row per setting, in order" '[ $(wc -l < "$T/t.csv") -eq 4 ] && head -1 "$T/t.csv" | grep -q "^trees,global_accuracy,class_average_accuracy,global_accuracy_no_background,class_average_accuracy_no_background,mean_iou,train_seconds,predict_ms_per_frame" && [ "$(cut -d, -f1 "$T/t.csv" | tail -3 | tr "\n" " ")" = "1 2 4 " ]'
check "CSV figures are fractions" '$PY -c "
import csv,sys
rows=list(csv.DictReader(open(sys.argv[1])))
assert len(rows)==3
for r in rows:
    for k in (\"global_accuracy\",\"class_average_accuracy\",\"mean_iou\"):
        assert 0<=float(r[k])<=1, r
    assert float(r[\"train_seconds\"])>0
" "$T/t.csv"'
check "JSON: format, axes, three points, frames" '$PY -c "
import json,sys
j=json.load(open(sys.argv[1]))
assert j[\"format\"]==\"tofworkbench.sweep\" and j[\"version\"]==1
assert j[\"axes\"]==[{\"parameter\":\"trees\",\"values\":[\"1\",\"2\",\"4\"]}]
assert [p[\"values\"][\"trees\"] for p in j[\"points\"]]==[\"1\",\"2\",\"4\"]
assert j[\"trainingFrames\"]==4 and j[\"heldOutFrames\"]==2 and not j[\"cancelled\"]
" "$T/t.json"'
check "SVG parses as XML, with the accuracy and time panels" '$PY -c "import xml.dom.minidom,sys; d=xml.dom.minidom.parse(sys.argv[1]); assert d.documentElement.tagName==\"svg\"; t=[n.firstChild.data for n in d.getElementsByTagName(\"text\")]; assert any(\"accuracy\" in s for s in t) and any(\"training (s)\" in s for s in t) and \"class average\" in t" "$T/t.svg"'
check "PNG: a PNG file" '[ "$(head -c 8 "$T/t.png" | od -An -tx1 | tr -d " \n")" = "89504e470d0a1a0a" ]'

"$CLI" sweep "$T/mix" --param trees=1,2 --param max-depth=3,5 --hold-out-every 3 "${FAST[@]}" --csv "$T/two.csv" --svg "$T/two.svg" --png "$T/two.png" > "$T/out2.txt" 2> "$T/err.txt"; rc=$?
check "two parameters: exit 0, four rows, a heat map" '[ $rc -eq 0 ] && [ $(wc -l < "$T/two.csv") -eq 5 ] && head -1 "$T/two.csv" | grep -q "^trees,max-depth,global_accuracy" && grep -q "^2,5," "$T/two.csv" && $PY -c "import xml.dom.minidom,sys; d=xml.dom.minidom.parse(sys.argv[1]); assert len(d.getElementsByTagName(\"rect\"))>=5; assert any(\"Class-average accuracy\" in n.firstChild.data for n in d.getElementsByTagName(\"text\"))" "$T/two.svg" && [ -s "$T/two.png" ]'

"$CLI" sweep "$T/mix" --param leaves=1,2 --hold-out-every 3 "${FAST[@]}" --csv "$T/bad.csv" 2> "$T/err.txt"; rc=$?
check "a bad parameter name: exit 1, named with the valid ones, nothing written" '[ $rc -eq 1 ] && grep -q "no sweep parameter '"'"'leaves'"'"' (trees, max-depth" "$T/err.txt" && [ ! -e "$T/bad.csv" ]'
"$CLI" sweep "$T/mix" --param trees=5,0 --hold-out-every 3 "${FAST[@]}" --csv "$T/bad.csv" 2> "$T/err.txt"; rc=$?
check "a value out of range: exit 1, parameter, value and range named" '[ $rc -eq 1 ] && grep -q "sweep parameter trees: value '"'"'0'"'"' is outside its range 1..1000" "$T/err.txt" && [ ! -e "$T/bad.csv" ]'
"$CLI" sweep "$T/mix" --param trees=5 --param max-depth=8,deep --hold-out-every 3 "${FAST[@]}" 2> "$T/err.txt"; rc=$?
check "a value of the wrong kind: exit 1, named" '[ $rc -eq 1 ] && grep -q "sweep parameter max-depth: '"'"'deep'"'"' is not a whole number" "$T/err.txt"'
"$CLI" sweep "$T/mix" --param trees=1 --hold-out-every 3 --keep-models "${FAST[@]}" 2> "$T/err.txt"; rc=$?
check "--keep-models needs a project" '[ $rc -eq 1 ] && grep -q "is not a project" "$T/err.txt"'
"$CLI" sweep "$T/mix" --param trees=1 --hold-out-every 3 "${FAST[@]}" --png "$T/plot.jpg" 2> "$T/err.txt"; rc=$?
check "--png must be a .png" '[ $rc -eq 1 ] && grep -q "must end in .png" "$T/err.txt" && [ ! -e "$T/plot.jpg" ]'

# Ctrl+C after the first row: the finished settings are written, exit 130.
"$CLI" sweep "$T/mix" --param trees=1-20 --hold-out-every 3 "${FAST[@]}" --csv "$T/int.csv" > "$T/int.txt" 2>&1 &
pid=$!
for i in $(seq 1 240); do sleep 0.25; grep -q "the whole sweep about" "$T/int.txt" && break; done
kill -INT $pid; wait $pid; rc=$?
rows=$(( $(wc -l < "$T/int.csv" 2>/dev/null || echo 1) - 1 ))
check "Ctrl+C keeps the finished settings: exit 130, 1..19 rows" '[ $rc -eq 130 ] && grep -q "cancelled: $rows of 20 setting(s) finished" "$T/int.txt" && [ $rows -ge 1 ] && [ $rows -lt 20 ]'

exit $fail
