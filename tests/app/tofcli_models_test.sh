#!/usr/bin/env bash
# tofcli models: a project's models/ folder as the workbench keeps it, listed and exported with
# a model card; clear errors, exit 1 and nothing written for a wrong project, index or path.
# Usage: tofcli_models_test.sh path/to/tofcli
set -u
CLI="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
. "$(dirname "$0")/tofcli_checks.sh"  # check NAME COMMANDS; --list, --record DIR, --result DIR NAME

check "tofcli models --help" '"$CLI" models --help > "$T/h.txt" && grep -qi "usage" "$T/h.txt" && grep -q -- "--export N FILE" "$T/h.txt" && grep -q "model card" "$T/h.txt"'
check "tofcli --help lists models" '"$CLI" --help | grep -E -q "^  models +List the models"'

"$CLI" synth -k object-mix -n 2 -s 9 -o "$T/mix" -q > /dev/null
"$CLI" train "$T/mix" --frames 0-1 --pool 60 --candidates 30 --trees 2 -q -o "$T/m.tofforest" > /dev/null
"$CLI" project new "$T/proj" --classes background,cup > /dev/null
check "a project without models says so" '"$CLI" models "$T/proj" | grep -q "has no models yet"'

# As the workbench names them: the UTC time of training, "-live" for Live mode's.
mkdir -p "$T/proj/models"
cp "$T/m.tofforest" "$T/proj/models/20261223-211503-042.tofforest"
cp "$T/m.tofforest" "$T/proj/models/20261223-211604-042-live.tofforest"
check "export last is the newest" '"$CLI" models "$T/proj" --export last "$T/last.tofforest" | grep -q "model 1 (20261223-211604-042-live)" && test -s "$T/last.tofforest.md"'
head -c 3000 "$T/m.tofforest" > "$T/proj/models/20261223-211705-042-live.tofforest"
"$CLI" models "$T/proj" > "$T/list.txt"; rc=$?
check "list: index, file, time, kind, classes, oldest first" '[ $rc -eq 0 ] && grep -q "3 model(s)" "$T/list.txt" && grep -E -q "^ +0  20261223-211503-042.tofforest +2026-12-23 21:15:03  train  background,.*: [0-9]+ pixels, [0-9]+ classes" "$T/list.txt" && grep -E -q "^ +1  20261223-211604-042-live.tofforest +2026-12-23 21:16:04  live " "$T/list.txt"'
check "list names a broken model and goes on" 'grep -E -q "^ +2  20261223-211705-042-live.tofforest .* UNREADABLE: .*20261223-211705-042-live.tofforest" "$T/list.txt"'

check "export writes the model and its card" '"$CLI" models "$T/proj" --export 1 "$T/out.tofforest" | grep -q "out.tofforest.md" && grep -q "# Model card: out.tofforest" "$T/out.tofforest.md" && "$CLI" predict "$T/out.tofforest" "$T/mix" --frames 0 -q -o "$T/pred" > /dev/null'
"$CLI" models "$T/proj" --export last "$T/broken.tofforest" 2> "$T/err.txt"; rc=$?
check "export of a broken model: exit 1, names it, writes nothing" '[ $rc -eq 1 ] && grep -q "20261223-211705-042-live.tofforest" "$T/err.txt" && [ ! -e "$T/broken.tofforest" ] && [ ! -e "$T/broken.tofforest.md" ]'
cp "$T/out.tofforest.md" "$T/card.before"
"$CLI" models "$T/proj" --export 0 "$T/out.tofforest" 2> "$T/err.txt"; rc=$?
check "export does not overwrite silently" '[ $rc -eq 1 ] && grep -q -- "exists; pass --overwrite" "$T/err.txt" && cmp -s "$T/out.tofforest.md" "$T/card.before"'
check "export --overwrite replaces both" '"$CLI" models "$T/proj" --export 0 "$T/out.tofforest" --overwrite > /dev/null && grep -q "# Model card: out.tofforest" "$T/out.tofforest.md"'

"$CLI" models "$T/nothing" 2> "$T/err.txt"; rc=$?
check "no project: exit 1, says so" '[ $rc -eq 1 ] && grep -q "nothing: not a project (no project.json" "$T/err.txt"'
"$CLI" models "$T/mix" --export 0 "$T/x.tofforest" 2> "$T/err.txt"; rc=$?
check "a recording is not a project" '[ $rc -eq 1 ] && grep -q "not a project" "$T/err.txt" && [ ! -e "$T/x.tofforest" ]'
"$CLI" models "$T/proj" --export 7 "$T/x.tofforest" 2> "$T/err.txt"; rc=$?
check "index out of range: exit 1, names the range" '[ $rc -eq 1 ] && grep -q "has no model 7: it has 3 (0-2" "$T/err.txt" && [ ! -e "$T/x.tofforest" ]'
"$CLI" models "$T/proj" --export two "$T/x.tofforest" 2> "$T/err.txt"; rc=$?
check "an index that is not a number" '[ $rc -eq 1 ] && grep -q "'"'"'two'"'"' is not a model index" "$T/err.txt" && [ ! -e "$T/x.tofforest" ]'
"$CLI" models "$T/proj" --export 0 "$T/no/such/dir/m.tofforest" 2> "$T/err.txt"; rc=$?
check "unwritable path: exit 1, names the folder" '[ $rc -eq 1 ] && grep -q "no/such/dir.* does not exist" "$T/err.txt" && [ ! -e "$T/no" ]'
mkdir -p "$T/adir"
"$CLI" models "$T/proj" --export 0 "$T/adir" 2> "$T/err.txt"; rc=$?
check "a folder as FILE is refused" '[ $rc -eq 1 ] && grep -q "is a folder" "$T/err.txt" && [ -z "$(ls -A "$T/adir")" ]'
"$CLI" models "$T/proj" --export 0 2> "$T/err.txt"; rc=$?
check "--export needs N and FILE: usage error" '[ $rc -eq 2 ] && grep -q -- "--export" "$T/err.txt"'
"$CLI" project new "$T/empty" --preset empty > /dev/null
"$CLI" models "$T/empty" --export last "$T/x.tofforest" 2> "$T/err.txt"; rc=$?
check "export from a project without models" '[ $rc -eq 1 ] && grep -q "has no models to export" "$T/err.txt"'

exit $fail
