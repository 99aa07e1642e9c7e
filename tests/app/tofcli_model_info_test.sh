#!/usr/bin/env bash
# tofcli model-info: the tables of what a model's forest uses, as text, JSON and CSV; every table
# sums to the split nodes; clear errors, exit 1 and nothing written for a missing, truncated or
# edited model.
# Usage: tofcli_model_info_test.sh path/to/tofcli
set -u
CLI="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
. "$(dirname "$0")/tofcli_checks.sh"  # check NAME COMMANDS; --list, --record DIR, --result DIR NAME

check "tofcli model-info --help has an example" '"$CLI" model-info --help > "$T/h.txt" && grep -qi "usage" "$T/h.txt" && grep -q -- "--json FILE" "$T/h.txt" && grep -q "Example: tofcli model-info" "$T/h.txt"'
check "tofcli --help lists model-info" '"$CLI" --help | grep -E -q "^  model-info +What a model"'

"$CLI" synth -k object-mix -n 2 -s 9 -o "$T/mix" -q > /dev/null
"$CLI" train "$T/mix" --frames 0-1 --pool 60 --candidates 30 --trees 2 --depth 6 -q -o "$T/m.tofforest" > /dev/null
"$CLI" model-info "$T/m.tofforest" --json "$T/i.json" --csv "$T/i.csv" > "$T/out.txt"; rc=$?
check "text: header, tables, depth table" '[ $rc -eq 0 ] && grep -E -q "^model m.tofforest: 2 tree\(s\), maximum depth 6" "$T/out.txt" && grep -q "^By channel" "$T/out.txt" && grep -q "^By function" "$T/out.txt" && grep -E -q "^ +depth +splits +leaves" "$T/out.txt" && grep -q "^information gain: [0-9.]* bits per tree" "$T/out.txt" && grep -q "^Training pixels per leaf: median" "$T/out.txt"'
check "JSON: every table sums to the split nodes, leaves within the maximum depth" '/usr/bin/python3 - "$T/i.json" <<PY
import json, sys
j = json.load(open(sys.argv[1]))
n = j["splitNodes"]
assert n > 0 and len(j["splits"]) == n, n
for t in ("byGroup", "byKind", "byChannel", "byFunction"):
    assert sum(r["splits"] for r in j[t]) == n, t
    for r in j[t]: assert sum(r["perDepth"]) == r["splits"], (t, r)
assert sum(j["splitsPerDepth"]) == n
assert sum(j["leafDepths"]) == j["leaves"] == n + j["trees"]
assert j["deepestLeaf"] <= j["maxDepth"] == 6 and len(j["leafDepths"]) == j["deepestLeaf"] + 1
assert all(s["depth"] < 6 for s in j["splits"]) and j["hasGain"] is True and j["hasLeafPixels"] is True
for t in ("byGroup", "byKind", "byChannel", "byFunction"):
    assert abs(sum(r["gain"] for r in j[t]) - j["totalGain"]) < 1e-9, t
assert abs(sum(j["gainPerDepth"]) - j["totalGain"]) < 1e-9 and j["totalGain"] > 0
assert all(s["gain"] > 0 and s["samples"] > 0 for s in j["splits"])
assert sum(j["leafPixelHistogram"]) == j["leaves"] == len(j["leafPixels"])
roots = {s["tree"]: s["samples"] for s in j["splits"] if s["node"] == 0}
assert sum(j["leafPixels"]) == sum(roots.values()), (sum(j["leafPixels"]), roots)
PY'
check "CSV: long form, totals equal the JSON" '/usr/bin/python3 - "$T/i.csv" "$T/i.json" <<PY
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
j = json.load(open(sys.argv[2]))
assert list(rows[0].keys()) == ["table", "key", "depth", "count"]
tot = {r["key"]: int(r["count"]) for r in rows if r["table"] == "channel" and r["depth"] == "all"}
assert tot == {r["key"]: r["splits"] for r in j["byChannel"]}, tot
leaves = [int(r["count"]) for r in rows if r["table"] == "depth" and r["key"] == "leaves"]
assert leaves == j["leafDepths"]
PY'

"$CLI" model-info "$T/none.tofforest" 2> "$T/err.txt" > /dev/null; rc=$?
check "a missing model: exit 1, names it" '[ $rc -eq 1 ] && grep -q "none.tofforest" "$T/err.txt"'
head -c 3000 "$T/m.tofforest" > "$T/cut.tofforest"
"$CLI" model-info "$T/cut.tofforest" --json "$T/cut.json" 2> "$T/err.txt" > /dev/null; rc=$?
check "a truncated model: exit 1, names it, writes nothing" '[ $rc -eq 1 ] && grep -q "tofcli: error: .*cut.tofforest" "$T/err.txt" && [ ! -e "$T/cut.json" ]'
sed 's/"maxDepth": 6/"maxDepth": 7/' "$T/m.tofforest" > "$T/edited.tofforest"
"$CLI" model-info "$T/edited.tofforest" 2> "$T/err.txt" > /dev/null; rc=$?
check "an edited model: exit 1, says the digest does not match" '[ $rc -eq 1 ] && grep -q "does not match its digest" "$T/err.txt"'
"$CLI" model-info "$T/mix" 2> "$T/err.txt" > /dev/null; rc=$?
check "a folder: exit 1, says so" '[ $rc -eq 1 ] && grep -q "is a folder" "$T/err.txt"'
"$CLI" model-info "$T/m.tofforest" --json "$T/no/such/dir/i.json" 2> "$T/err.txt" > /dev/null; rc=$?
check "unwritable --json: exit 1, names the folder" '[ $rc -eq 1 ] && grep -q "no/such/dir.* does not exist" "$T/err.txt"'
"$CLI" model-info 2> "$T/err.txt" > /dev/null; rc=$?
check "no model: usage error" '[ $rc -eq 2 ]'

exit $fail
