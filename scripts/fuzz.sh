#!/usr/bin/env bash
# Builds the fuzz preset (clang, libFuzzer + ASan + UBSan; tof_core and fuzz/ only), makes the seed
# corpora (scripts/fuzz-corpus.sh) and runs every fuzz target for SECONDS (default 60), then
# writes build/fuzz/report.md: executions, rate, new corpus entries, and any crash, leak, hang or
# allocation above the reader's bound (docs/reliability.md).
#   scripts/fuzz.sh [SECONDS] [TARGET ...]
# Environment: FUZZ_JOBS (targets run at once, default 1), FUZZ_NO_BUILD=1 (use the targets built),
# FUZZ_NO_CORPUS=1 (keep build/fuzz/corpus as it is, with what earlier runs added), FUZZ_RUNS=N
# (stop a target after N executions, before SECONDS if it gets there: FUZZ_RUNS=1000000 is the
# issue's million).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
build=build/fuzz

if [ "${FUZZ_NO_BUILD:-0}" != 1 ]; then
  [ -f "$build/CMakeCache.txt" ] || cmake --preset fuzz > /dev/null
  flock /tmp/tofbuild.lock nice -n 10 cmake --build --preset fuzz
fi
[ "${FUZZ_NO_CORPUS:-0}" = 1 ] || scripts/fuzz-corpus.sh

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then read -r -a targets < <(tr ";" " " < "$build/fuzz_targets.txt") || true; fi

# The largest single allocation each reader may make, in MB (libFuzzer's -malloc_limit_mb): the
# bounds the readers declare (core/io/frame.h: depth-grid images at most 4096 a side, colour at
# most 8192x6144; the codecs' 2^30 pixels never reached through these readers), with room for
# the decoders' own buffers. Anything larger is reported as a finding.
limit_mb() {
  case "$1" in
    frame_streams|label_png) echo 256 ;;            # a 32x24 recording: the header check refuses other sizes
    imported_frame|pcd|azure_mkv) echo 768 ;;       # a 4096x4096 float frame (64 MB), 8192x6144 colour (150 MB), x3 for conversions
    mat_v5) echo 256 ;;
    *) echo 128 ;;                                   # JSON and text index files: bounded by the file
  esac
}

# The longest input, in bytes (libFuzzer's -max_len; its own default is the largest seed, at most
# 1 MB). The readers of images, clouds and .mkv files take their whole input through per-pixel
# code, so a 600 KB real frame runs at a hundred executions a second and holds the rest back.
# These three take inputs of up to 64 KB: their small seeds, and the real files' first 64 KB
# (headers, attachments, the first rows). The real files are read whole by the normal suite and
# by the fuzz_replay_* entries, with mutations.
max_len() {
  case "$1" in
    imported_frame|pcd|azure_mkv) echo 65536 ;;
    *) echo 0 ;;                                      # libFuzzer's default
  esac
}

mkdir -p "$build/logs" "$build/artifacts"
run_one() {
  local t=$1 log=$build/logs/$1.log extra=()
  mkdir -p "$build/artifacts/$t" "$build/corpus/$t"
  [ "$(max_len "$t")" = 0 ] || extra+=(-max_len="$(max_len "$t")")
  [ -z "${FUZZ_RUNS:-}" ] || extra+=(-runs="$FUZZ_RUNS")
  nice -n 10 "$build/fuzz/fuzz_$t" "$build/corpus/$t" -max_total_time="$seconds" -print_final_stats=1 \
    -rss_limit_mb=2048 -malloc_limit_mb="$(limit_mb "$t")" -timeout=10 -artifact_prefix="$build/artifacts/$t/" \
    "${extra[@]}" > "$log" 2>&1 || true
}
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "${FUZZ_JOBS:-1}" ]; then wait -n; running=$((running - 1)); fi
done
wait

report=$build/report.md
{
  echo "# Fuzzing report"
  echo
  echo "$(date -u '+%Y-%m-%d %H:%M UTC'), ${seconds} s per target, commit $(git rev-parse --short HEAD)."
  echo
  echo "| target | executions | exec/s | seconds | corpus | max input bytes | malloc limit MB | peak RSS MB | result |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---|"
  for t in "${targets[@]}"; do
    log=$build/logs/$t.log
    fstat() { grep -o "stat::$1: *[0-9]*" "$log" | tail -1 | grep -o '[0-9]*$' || echo "-"; }
    execs=$(fstat number_of_executed_units)
    rate=$(fstat average_exec_per_sec)
    # (libFuzzer prints no "Done" line after a finding)
    secs=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | tail -1 | grep -o 'in [0-9]*' | grep -o '[0-9]*' || echo "-")
    rss=$(fstat peak_rss_mb)
    files=$(find "$build/corpus/$t" -type f | wc -l)
    result="clean"
    if grep -q "ERROR: AddressSanitizer\|ERROR: LeakSanitizer\|runtime error:\|ERROR: libFuzzer\|==ERROR\|deadly signal\|Timeout\|out-of-memory\|malloc(.*) exceeds" "$log"; then
      what=$(grep -m1 -o "ERROR: AddressSanitizer: [a-z-]*\|ERROR: LeakSanitizer: [a-z ]*\|runtime error: .*\|out-of-memory ([a-z]*.*)\|malloc([0-9]*)\|ERROR: libFuzzer: [a-z-]*\|Timeout after [0-9]* seconds\|terminate called.*" "$log" | head -1)
      result="FOUND: ${what:-see log} ($(ls "$build/artifacts/$t" | head -1))"
    fi
    echo "| $t | $execs | $rate | $secs | $files | $(m=$(max_len "$t"); [ "$m" = 0 ] && echo "1 MB" || echo "$m") | $(limit_mb "$t") | $rss | $result |"
  done
  echo
  echo "Logs: $build/logs/<target>.log; crashing inputs: $build/artifacts/<target>/."
} > "$report"
cat "$report"
