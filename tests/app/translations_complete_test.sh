#!/usr/bin/env bash
# Every string in the German translation is translated (no "unfinished" entries left behind by
# lupdate). Usage: translations_complete_test.sh path/to/tofworkbench_de.ts
set -u
ts="$1"
n=$(grep -c 'type="unfinished"' "$ts")
if [ "$n" -ne 0 ]; then
  echo "FAIL: $n untranslated strings in $ts:"; grep -B1 'type="unfinished"' "$ts" | grep '<source>'
  exit 1
fi
echo "ok: $(grep -c '<source>' "$ts") strings, all translated"
