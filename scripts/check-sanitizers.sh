#!/usr/bin/env bash
# Builds the test suite under AddressSanitizer + UndefinedBehaviorSanitizer (preset asan,
# build/asan) and/or ThreadSanitizer (preset tsan, build/tsan) and runs it (docs/reliability.md).
#   scripts/check-sanitizers.sh [asan|tsan|both] [CTEST_REGEX]
# asan: every target, then the whole suite but the packaging checks (see EXCLUDE below); GUI tests
#   run under xvfb-run as in the normal suite.
# tsan: the tests that run work on other threads (training and its cancellation, the live trainer,
#   the frame cache's prefetch, registration, imports and exports in the background, the widgets'
#   task runner) and the ones that run core's parallel loops, built alone: TSan slows a run 5 to
#   15 times. They run on every CPU against Debian's oneTBB rebuilt with TSan
#   (scripts/sanitizers/build-tbb-tsan.sh, into build/tbb-tsan, once per TBB version).
# CTEST_REGEX narrows either run (ctest -R). Environment: SAN_TARGETS (build only these targets,
# e.g. the GUI tests' and their programs when the core tests have run: docs/reliability.md),
# SAN_LABELS (ctest -L, e.g. 'gui|cli|widgets|runtime'), SAN_JOBS (build jobs, default 2),
# SAN_NO_BUILD=1 (run what is built), SAN_NICE (default 10: at 19 the builds got 1 to 2 % of a CPU
# beside other builds), SAN_TIMEOUT_FACTOR (default 6 for asan, 10 for tsan: every test's CTest
# TIMEOUT is multiplied by it, scripts/sanitizers/scale-test-timeouts.py), SAN_SYNTH_RENDERER=OFF
# (the synthetic renderer, which makes most core tests' recordings, built without the sanitizers,
# core/CMakeLists.txt: a bad-input test 17 s -> 6 s, Tracking at 640x480 317 s, unfinished after
# 1,442 s before; run Synth*, SyntheticRig* and TabletopObjects from a build with it ON; the value
# stays in the build tree's cache). The builds do not take
# /tmp/tofbuild.lock (that lock is for build/ci); the asan build makes the core test targets first,
# so that a run cut short still has them. The sanitizer options and suppressions
# (scripts/sanitizers/*.supp, third-party code only) come from the test presets in CMakePresets.json.
# Writes build/<preset>/sanitizer-report.txt: build and test minutes, failures.
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-both}
regex=${2:-}
jobs=${SAN_JOBS:-2}
nice=${SAN_NICE:-10}
CORE_TARGETS=(tof_core_tests tof_kill_tests tof_kill_writer tof_resource_tests)

# Not run under the sanitizers: the .deb and install checks (packaging, no code of ours runs
# differently), runtime_links (what the shipped library links: a sanitizer build links the
# sanitizers' runtimes by design) and the Python runtime (python3 would need libasan preloaded to load our library).
EXCLUDE='^(runtime_links|package_deb|package_deb_install|package_deb_upgrade|install_metainfo_valid|install_desktop_file_valid|install_bash_completion|runtime_python|runtime_install_example|no_binary_links_qt5|include_layers|german_translation_complete)$'

# The tests whose work runs on other threads (tests/core, tests/widgets, tests/app: training and its
# cancellation, live retraining while painting, background colour registration, exports, the label
# store's writing lane, the thumbnail and retiring threads); CollectiveBatch
# and ShardedTraining also switch between ucontext tasks on one thread (annotated for TSan).
TSAN_TESTS='^(Forest\.Cancelling|PixelForest\.SameSeedSameModelAndCancelled|LiveTrainerTest\.|FrameCache\.|Registration\.|ModelHistory\.|ImportBadInput\.CancelLeavesNothingBehind|Recording\.CancelledGeneration|ObjectCrops\.CancelledOrRefused|ClassEdits\.Cancelling|CollectiveBatch\.|ShardedTraining\.|widgets_ClassifierComparison_|widgets_ImportDialog_|widgets_TimelineStrip_|widgets_LatestJob_|objects_export_|workbench_gui_|label_journal_gui_|recording_switch_gui_|open_during_class_edit_gui_)'
# With oneTBB built with TSan (below), the tests that run core's parallel loops (tbb::parallel_for
# and cv::parallel_for_, whose backend here is TBB) on every CPU: at least one test per file with a
# loop (calib, features, forest, geometry, io, objects, preprocess, registration, synth), the
# quick ones of each suite (under TSan a test takes 5 to 15 times as long).
TSAN_LOOP_TESTS='Surface\.|SurfaceLattice\.|Preprocess\.|AzureKinectRegistration\.|FeatureCache\.|FeatureReliability\.|Forest\.|ForestMaps\.|PixelForest\.|PixelPredict\.|LabelNext\.|ObjectsCrossvalConfusion\.Json|ObjectsSegmentation\.|ObjectsMatch\.|TabletopObjects\.|Recording\.|SynthGenerator\.|DepthCheck\.NeedsBoards|SyntheticRigCalibration\.|Tracking\.(Csv|EmptyTable|BadSettings)|ModelInfoTrained\.|ObjectCrops\.|FrameRecognition\.|CollectedViews\.|ObjectsCrossvalDenseSift\.|OpenCVSampleChessboard\.ImageLists|Fpfh\.EightLanesAndFourLanes'
TSAN_ALL_TESTS="${TSAN_TESTS%)}|$TSAN_LOOP_TESTS)"
# The GUI tests' fixtures are made by tofcli (workbench_gui_demo) and tof_test_recordings, so they
# are built under TSan too.
TSAN_TARGETS=(tof_core_tests tofcli tof_test_recordings tof_widget_classifier_comparison_test tof_widget_import_dialog_test
  tof_widget_timeline_strip_test tof_widget_latest_job_test tof_objects_export_tests tof_workbench_gui_tests tof_label_journal_gui_tests
  tof_recording_switch_gui_tests tof_open_during_class_edit_gui_tests)

# The test preset's environment (sanitizer options and suppressions), exported for the build as
# well: gtest_discover_tests runs each test executable when it is linked.
preset_env() {
  /usr/bin/python3 - "$1" "$PWD" <<'PY'
import json, os, re, shlex, sys
name, root = sys.argv[1], sys.argv[2]
for p in json.load(open("CMakePresets.json"))["testPresets"]:
    if p["name"] == name:
        for k, v in p.get("environment", {}).items():
            v = re.sub(r"\$penv\{(\w+)\}", lambda m: os.environ.get(m.group(1), ""), v.replace("${sourceDir}", root))
            print(f"export {k}={shlex.quote(v)}")
PY
}

# The check of tsan.supp against OpenCV's loops (scripts/sanitizers/opencv_tsan_probe.cpp), run
# with the oneTBB built with TSan before the tests: its `clean` run, which without the suppressions
# gives TSan reports of the kind they are for, must give none, and its `racy` run must still report
# the race planted in a loop body of ours, at that line. Either failing stops the run, as the
# suppressions then hide too little (every test with an OpenCV loop would fail) or too much.
check_tsan_supp() {
  local out=build/tsan/supp-probe line
  rm -rf "$out" && mkdir -p "$out"
  "${CXX:-g++}" -std=c++17 -O1 -g -fsanitize=thread -I/usr/include/opencv4 scripts/sanitizers/opencv_tsan_probe.cpp \
    -o "$out/opencv_tsan_probe" -lopencv_imgproc -lopencv_core ||
    { echo "check-sanitizers: the probe scripts/sanitizers/opencv_tsan_probe.cpp did not build" >&2; return 1; }
  line=$(grep -n 'the planted race' scripts/sanitizers/opencv_tsan_probe.cpp | cut -d: -f1)
  probe() { TSAN_OPTIONS="$TSAN_OPTIONS:halt_on_error=0:exitcode=66:log_path=$PWD/$out/report-$1" "$out/opencv_tsan_probe" "$1" > /dev/null; }
  local rc=0 && probe clean || rc=$?
  [ "$rc" = 0 ] || {
    echo "check-sanitizers: with scripts/sanitizers/tsan.supp, TSan still reports OpenCV's loops in the probe (code $rc, reports in $out): the suppressions no longer match this TBB or OpenCV" >&2
    return 1
  }
  rc=0 && probe racy || rc=$?
  [ "$rc" = 66 ] && grep -A1 -h '^  \(Read\|Write\|Previous\)' "$out"/report-racy.* | grep "opencv_tsan_probe.cpp:$line" > /dev/null || {
    echo "check-sanitizers: with scripts/sanitizers/tsan.supp, TSan did not report the race planted in the probe at line $line (code $rc): the suppressions hide too much" >&2
    return 1
  }
  echo "TSan: tsan.supp checked with $out (OpenCV's loops: no report; the planted race: reported)"
}

run() {
  local preset=$1 dir=build/$1 report=build/$1/sanitizer-report.txt
  eval "$(preset_env "$preset")"
  [ -f "$dir/CMakeCache.txt" ] || nice -n "$nice" cmake --preset "$preset" > /dev/null
  [ -z "${SAN_SYNTH_RENDERER:-}" ] ||
    nice -n "$nice" cmake -S . -B "$dir" -DTOF_SANITIZE_SYNTH_RENDERER="$SAN_SYNTH_RENDERER" > /dev/null
  local t0 t1 t2 rc=0
  t0=$(date +%s)
  if [ "${SAN_NO_BUILD:-0}" != 1 ]; then
    if [ -n "${SAN_TARGETS:-}" ]; then
      read -r -a targets <<< "$SAN_TARGETS"
      nice -n "$nice" cmake --build --preset "$preset" -j"$jobs" --target "${targets[@]}"
    elif [ "$preset" = tsan ]; then
      nice -n "$nice" cmake --build --preset "$preset" -j"$jobs" --target "${TSAN_TARGETS[@]}"
    else
      nice -n "$nice" cmake --build --preset "$preset" -j"$jobs" --target "${CORE_TARGETS[@]}"
      nice -n "$nice" cmake --build --preset "$preset" -j"$jobs"
    fi
  fi
  t1=$(date +%s)
  local factor=${SAN_TIMEOUT_FACTOR:-$([ "$preset" = tsan ] && echo 10 || echo 6)}
  /usr/bin/python3 scripts/sanitizers/scale-test-timeouts.py "$dir" "$factor"
  # (for tsan: whether oneTBB with TSan is there decides the list and how the tests run, below)
  local tbb_tsan=0
  if [ "$preset" = tsan ] && nice -n "$nice" scripts/sanitizers/build-tbb-tsan.sh build/tbb-tsan; then tbb_tsan=1; fi
  [ "$tbb_tsan" = 0 ] || LD_LIBRARY_PATH="$PWD/build/tbb-tsan/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" check_tsan_supp || exit 1
  # Qt Test ends a test function after 300 s on its own (QTEST_FUNCTION_TIMEOUT, in ms): scaled
  # with the CTest timeouts, as the sanitizers slow the GUI tests as much (under TSan beside other
  # work, the 4K scrubbing test's function ran past its 300 s and was failed for that alone)
  export QTEST_FUNCTION_TIMEOUT=$((300000 * factor))
  # and so are the GUI and widget tests' own waits (tests/support/timeouts.h)
  export TOF_TEST_TIMEOUT_FACTOR=$factor
  local args=(--preset "$preset" -E "$EXCLUDE")
  if [ -n "$regex" ]; then
    args+=(-R "$regex")
  elif [ "$preset" = tsan ] && [ -z "${SAN_LABELS:-}" ]; then
    # (the loop tests check nothing on one CPU: TBB makes no worker threads there)
    if [ "$tbb_tsan" = 1 ]; then args+=(-R "$TSAN_ALL_TESTS"); else args+=(-R "$TSAN_TESTS"); fi
  fi
  [ -z "${SAN_LABELS:-}" ] || args+=(-L "$SAN_LABELS")
  # TSan needs oneTBB built with TSan: Debian's libtbb.so.12 is not, so its hand-off of a loop's
  # pieces to the worker threads is invisible to TSan and every parallel_for is reported.
  # scripts/sanitizers/build-tbb-tsan.sh builds Debian's own source of it with TSan (a minute), and
  # it goes first on LD_LIBRARY_PATH (same soname and ABI), so that the tests run on every CPU and
  # TSan checks the loop bodies too. Where that library cannot be made (no access to Debian's
  # archive), each test runs on one CPU instead (taskset: with one CPU in the affinity mask TBB makes
  # no workers, and what TSan checks is the threads of ours), one ctest per CPU running every n-th
  # entry (-I start,,n; the fixtures run in each, which they allow) (docs/reliability.md).
  # Every report goes to a file of its own (build/tsan/tsan-reports/report.<pid>) and a test with
  # one goes on to the end (halt_on_error=0), so that one run lists them all; it still fails (exit
  # code 66).
  if [ "$preset" = tsan ]; then
    rm -rf "$dir/tsan-reports" && mkdir -p "$dir/tsan-reports"
    # (the test preset's TSAN_OPTIONS end with $TOF_TSAN_OPTIONS, so these come last and win)
    export TOF_TSAN_OPTIONS="halt_on_error=0:log_path=$PWD/$dir/tsan-reports/report"
    local cpus i pids=()
    if [ "$tbb_tsan" = 1 ]; then
      export LD_LIBRARY_PATH="$PWD/build/tbb-tsan/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
      echo "TSan: oneTBB with TSan ($(cat build/tbb-tsan/VERSION)), tests on every CPU" | tee "$dir/sanitizer-ctest.log"
      nice -n "$nice" ctest "${args[@]}" -j"$(nproc)" --output-log "$dir/sanitizer-ctest-output.log" 2>&1 |
        tee -a "$dir/sanitizer-ctest.log" || rc=1
    else
      echo "TSan: no oneTBB with TSan (above), so each test runs on one CPU and TBB's loop bodies are not checked (the loop tests left out)" |
        tee "$dir/sanitizer-ctest.log"
      cpus=$(nproc)
      for ((i = 0; i < cpus; i++)); do
        taskset -c "$i" nice -n "$nice" ctest "${args[@]}" -j1 -I "$((i + 1)),,$cpus" --output-log "$dir/sanitizer-ctest-output.$i.log" \
          > "$dir/sanitizer-ctest.$i.log" 2>&1 &
        pids+=($!)
      done
      for i in "${pids[@]}"; do wait "$i" || rc=1; done
      cat "$dir"/sanitizer-ctest.[0-9]*.log | tee -a "$dir/sanitizer-ctest.log"
    fi
    echo "TSan reports: $(ls "$dir/tsan-reports" | wc -l) files in $dir/tsan-reports" | tee -a "$dir/sanitizer-ctest.log"
  else
    nice -n "$nice" ctest "${args[@]}" 2>&1 | tee "$dir/sanitizer-ctest.log" || rc=1
  fi
  t2=$(date +%s)
  {
    echo "$preset on $(git rev-parse --short HEAD), $(date -u '+%F %H:%M UTC')"
    echo "build: $(( (t1 - t0) / 60 )) min $(( (t1 - t0) % 60 )) s; tests: $(( (t2 - t1) / 60 )) min $(( (t2 - t1) % 60 )) s"
    grep -E "^TSan: |tests passed|tests failed|\(Failed\)|\(Timeout\)|\(Subprocess aborted\)|Exception" "$dir/sanitizer-ctest.log" || true
  } > "$report"
  cat "$report"
  return $rc
}

status=0
case "$which" in
  asan) run asan || status=1 ;;
  tsan) run tsan || status=1 ;;
  both) run asan || status=1; run tsan || status=1 ;;
  *) echo "usage: scripts/check-sanitizers.sh [asan|tsan|both] [CTEST_REGEX]" >&2; exit 2 ;;
esac
exit $status
