#!/usr/bin/env bash
# The German translation is complete and up to date with the sources: no "unfinished" entry, and
# lupdate, run as `update_translations` runs it (same sources, include paths and options) into a
# temporary copy, changes nothing - a tr() string added or edited in the sources (missing in the
# .ts) or one no longer in them (obsolete) fails here until lupdate is run and the new entries
# are translated.
# Usage: translations_complete_test.sh TS [LUPDATE LUPDATE_PROJECT.cmake GenerateLUpdateProject.cmake]
#   (without the last three only the unfinished entries are checked)
set -u
ts="$1"
fail=0
n=$(grep -c 'type="unfinished"' "$ts")
if [ "$n" -ne 0 ]; then
  echo "FAIL: $n untranslated strings in $ts:"; grep -B1 'type="unfinished"' "$ts" | grep '<source>'
  fail=1
else
  echo "ok: $(grep -c '<source>' "$ts") strings, all translated"
fi
n=$(grep -cE 'type="(obsolete|vanished)"' "$ts")
if [ "$n" -ne 0 ]; then echo "FAIL: $n obsolete or vanished entries in $ts"; fail=1; fi

[ $# -ge 4 ] || exit $fail
lupdate="$2"; project_cmake="$3"; generator="$4"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cp "$ts" "$T/copy.ts"
# Qt's own project writer (what the lupdate target runs), then the copy as the only output.
sed "s|^set(lupdate_translations .*|set(lupdate_translations \"$T/copy.ts\")|" "$project_cmake" > "$T/project.cmake"
cmake -DIN_FILE="$T/project.cmake" -DOUT_FILE="$T/project.json" -P "$generator" || { echo "FAIL: lupdate project"; exit 1; }
if ! "$lupdate" -project "$T/project.json" -no-obsolete -locations none -silent > "$T/lupdate.log" 2>&1; then
  echo "FAIL: lupdate failed:"; cat "$T/lupdate.log"; exit 1
fi
if ! cmp -s "$ts" "$T/copy.ts"; then
  echo "FAIL: $ts is not up to date with the sources (run: cmake --build --preset ci --target update_translations,"
  echo "      then translate the new entries). lupdate would change:"
  diff -u "$ts" "$T/copy.ts" > "$T/diff.txt"
  if grep -qE '^[-+] *<(source|name)>' "$T/diff.txt"; then grep -E '^[-+] *<(source|name)>' "$T/diff.txt" | head -40
  else head -40 "$T/diff.txt"; fi
  fail=1
else
  echo "ok: lupdate finds no missing or obsolete message"
fi
exit $fail
