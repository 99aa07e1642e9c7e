#!/usr/bin/env bash
# The long checks that CI leaves out (docs/reliability.md, "The nightly job"), one after another on
# the same commit, with one summary: the sanitizers over the suite, the suite run again and again,
# and the fuzz targets from the corpora they have grown.
#   scripts/nightly.sh [STEP ...]    (default: every step, in this order)
#     asan      ASan + UBSan: every target, then the whole suite but the packaging checks, with the
#               synthetic renderer uninstrumented (scripts/check-sanitizers.sh asan)
#     renderer  the renderer's tests (Synth*, SyntheticRig*, TabletopObjects) with the renderer
#               instrumented too (a rebuild of two files and a relink of tof_core_tests)
#     tsan      TSan: the threaded tests and the loop tests, against oneTBB rebuilt with TSan
#     tsan-all  TSan over every entry of the suite but the packaging checks (every target built with
#               TSan; not in the default steps: 1 to 3 hours more, estimated from the suite's 1,500
#               test-seconds in ci and TSan's 5 to 15 times: a weekly step)
#     repeat    the whole suite in build/ci NIGHTLY_RUNS times in a row (scripts/check-determinism.sh)
#     fuzz      every fuzz target for NIGHTLY_FUZZ_SECONDS from build/fuzz/corpus as earlier nights
#               left it (made from the seeds the first time) (scripts/fuzz.sh)
#   scripts/nightly.sh --dry-run [STEP ...]   prints what each step would run
# Environment: NIGHTLY_RUNS (default 3: about 45 minutes), NIGHTLY_FUZZ_SECONDS (default 120 a
# target: 17 targets, 35 minutes), NIGHTLY_DIR (default build/nightly). Each step's output goes to
# NIGHTLY_DIR/<step>.log and its result to NIGHTLY_DIR/summary.md; a step that fails does not stop
# the ones after it. Exits 1 if any step failed or found something, 2 on a bad argument.
# Every step runs at the same commit: the script refuses a tree with changes to tracked files.
# On an idle two-CPU machine with warm caches the whole night is about 5 hours (asan 2, renderer
# 0.3, tsan 1 to 2, repeat 0.75, fuzz 0.6: measured on 2026-12-25, docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
all=(asan renderer tsan repeat fuzz)
runs=${NIGHTLY_RUNS:-3}
seconds=${NIGHTLY_FUZZ_SECONDS:-120}
dir=${NIGHTLY_DIR:-build/nightly}
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || { echo "nightly: NIGHTLY_RUNS must be a whole number above 0, not '$runs'" >&2; exit 2; }
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "nightly: NIGHTLY_FUZZ_SECONDS must be a whole number above 0, not '$seconds'" >&2; exit 2; }

# The command of a step (one line, run by bash -c) and the file whose lines say how it went.
command_of() {
  case "$1" in
    asan) echo "SAN_SYNTH_RENDERER=OFF scripts/check-sanitizers.sh asan" ;;
    renderer) echo "SAN_SYNTH_RENDERER=ON SAN_TARGETS=tof_core_tests scripts/check-sanitizers.sh asan '^(Synth|SyntheticRig|TabletopObjects)'" ;;
    tsan) echo "scripts/check-sanitizers.sh tsan" ;;
    tsan-all) echo "SAN_TARGETS=all scripts/check-sanitizers.sh tsan ." ;;
    repeat) echo "scripts/check-determinism.sh -n $runs -R ." ;;
    # (the first night makes the corpora from the seeds; later nights go on from what they grew)
    fuzz) echo "FUZZ_NO_CORPUS=\$([ -d build/fuzz/corpus ] && echo 1 || echo 0) scripts/fuzz.sh $seconds" ;;
  esac
}
report_of() {
  case "$1" in
    asan|renderer) echo build/asan/sanitizer-report.txt ;;
    tsan|tsan-all) echo build/tsan/sanitizer-report.txt ;;
    fuzz) echo build/fuzz/report.md ;;
  esac
}

# (a step is known when it has a command)
dry=0
steps=()
for a in "$@"; do
  case "$a" in
    --dry-run) dry=1 ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
    *) [ -n "$(command_of "$a")" ] || { echo "nightly: unknown step '$a' (steps: ${all[*]} tsan-all; see --help)" >&2; exit 2; }
       steps+=("$a") ;;
  esac
done
[ ${#steps[@]} -gt 0 ] || steps=("${all[@]}")

if [ "$dry" = 1 ]; then
  for s in "${steps[@]}"; do echo "$s: $(command_of "$s")"; done
  exit 0
fi
if ! git diff --quiet HEAD -- 2> /dev/null; then
  echo "nightly: the tree has changes to tracked files (git status); the steps would not test one commit" >&2
  exit 2
fi
mkdir -p "$dir"
commit=$(git rev-parse --short HEAD)
# clang and libFuzzer for the fuzz preset, on top of what the build and the tests need
scripts/install-deps.sh fuzz > "$dir/install-deps.log" 2>&1 ||
  { echo "nightly: scripts/install-deps.sh fuzz failed (its output: $dir/install-deps.log)" >&2; exit 1; }
# build/ci at this commit: the repeat step runs it, the fuzz corpora take their seeds from its tofcli
{ [ -f build/ci/CMakeCache.txt ] || cmake --preset ci; } > "$dir/build-ci.log" 2>&1 && cmake --build --preset ci >> "$dir/build-ci.log" 2>&1 ||
  { echo "nightly: build/ci does not build at $commit (its output: $dir/build-ci.log)" >&2; exit 1; }
summary=$dir/summary.md
{
  echo "# Nightly checks"
  echo
  echo "Commit $commit, started $(date -u '+%F %H:%M UTC') on $(nproc) CPUs; steps: ${steps[*]}."
  echo
} > "$summary"
status=0
for s in "${steps[@]}"; do
  log=$dir/$s.log report=$(report_of "$s")
  [ -z "$report" ] || rm -f "$report"
  t0=$(date +%s)
  rc=0
  bash -c "$(command_of "$s")" > "$log" 2>&1 || rc=$?
  secs=$(( $(date +%s) - t0 ))
  took="$((secs / 60)) min $((secs % 60)) s"
  result=passed
  [ "$rc" = 0 ] || result="FAILED (exit $rc)"
  # (fuzz.sh exits 0 after a finding: its report says FOUND on the target's row)
  if [ "$s" = fuzz ] && [ -f "$report" ] && grep -q "FOUND" "$report"; then result="FOUND something"; fi
  [ "$result" = passed ] || status=1
  {
    echo "## $s: $result, $took"
    echo
    echo "    $(command_of "$s")"
    echo
    if [ -n "$report" ] && [ -f "$report" ]; then
      if [ "$s" = fuzz ]; then
        echo "$(grep -c '| clean |$' "$report" || true) targets clean, $(grep -c '| FOUND' "$report" || true) found something:"
        echo; grep '^|' "$report"
      else sed 's/^/    /' "$report"; fi
    else
      # (no report file: the step's last lines say what happened)
      tail -n 12 "$log" | sed 's/^/    /'
    fi
    echo
    echo "Log: $log"
    echo
  } >> "$summary"
  echo "nightly: $s $result ($took)"
done
echo "Finished $(date -u '+%F %H:%M UTC')." >> "$summary"
cat "$summary"
exit $status
