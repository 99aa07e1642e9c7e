#!/usr/bin/env bash
# Runs CTest entries again and again and counts the failures: a test that fails now and then is a
# flaky one (issue 21 item 4). Every GUI test function and every tofcli check is an entry of its own
# (cmake/TofTestEntries.cmake), so the count names which.
#   scripts/check-determinism.sh [-n RUNS] [-R REGEX] [-LE LABELS] [-j JOBS] [--load] [--build DIR]
#     -n RUNS    how many times each entry runs (default 20)
#     -R REGEX   which entries (default: the GUI and tofcli ones, labels gui and cli)
#     -LE LABELS leaves out the entries with these labels (-LE 'gui|cli': the rest of the suite)
#     -j JOBS    entries at a time (default 2, as the ci test preset)
#     --load     the runs under `stress-ng --cpu 2` (installed by scripts/install-deps.sh dev)
#     --build    the build tree (default build/ci)
# Prints each pass's failures and, at the end, every entry that failed with how often; exits 1 if
# any did. The whole suite takes about 14 minutes, so 20 runs of it do not fit an afternoon: the
# default is the GUI and tofcli entries.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=20 regex="" exclude="" jobs=2 load=0 build=build/ci
while [ $# -gt 0 ]; do
  case "$1" in
    -n) runs="$2"; shift 2 ;;
    -R) regex="$2"; shift 2 ;;
    -LE) exclude="$2"; shift 2 ;;
    -j) jobs="$2"; shift 2 ;;
    --load) load=1; shift ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "check-determinism: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -f "$build/CTestTestfile.cmake" ] || { echo "check-determinism: $build is not a configured build tree" >&2; exit 2; }
select=()  # (-R and -LE together: the entries matching the regex but for those labels)
[ -n "$regex" ] && select+=(-R "$regex")
[ -n "$exclude" ] && select+=(-LE "$exclude")
[ ${#select[@]} -gt 0 ] || select=(-L 'gui|cli')

stress=""
if [ "$load" = 1 ]; then
  command -v stress-ng > /dev/null || scripts/install-deps.sh dev
  stress-ng --cpu 2 --quiet &
  stress=$!
  trap 'kill "$stress" 2> /dev/null; wait "$stress" 2> /dev/null || true' EXIT
  echo "check-determinism: under stress-ng --cpu 2 (pid $stress)"
fi

log=$(mktemp -d)
declare -A failed=()
total=0
start=$(date +%s)
for ((i = 1; i <= runs; ++i)); do
  t0=$(date +%s)
  (cd "$build" && ctest "${select[@]}" -j "$jobs" --output-on-failure > "$log/run$i.txt" 2>&1) || true
  names=$(sed -n 's/^[[:space:]]*[0-9]* - \(.*\) (\(Failed\|Timeout\|Not Run\|SEGFAULT\|Subprocess aborted\|Child aborted\|Exception\).*$/\1/p' "$log/run$i.txt")
  n=0
  for name in $names; do failed[$name]=$(( ${failed[$name]:-0} + 1 )); n=$((n + 1)); done
  total=$((total + n))
  entries=$(grep -c "Test *#" "$log/run$i.txt" || true)
  echo "run $i of $runs: $entries entries, $n failed, $(( $(date +%s) - t0 )) s${names:+: $(echo $names)}"
done
echo "check-determinism: $runs runs in $(( $(date +%s) - start )) s, $total failure(s); logs in $log"
for name in "${!failed[@]}"; do echo "  $name: failed ${failed[$name]} of $runs"; done
[ "$total" -eq 0 ]
