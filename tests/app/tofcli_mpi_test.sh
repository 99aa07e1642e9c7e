#!/usr/bin/env bash
# tofcli train / evaluate / predict --mpi (issue 25) under mpirun -np 2, 3 and 4 on this machine
# (--oversubscribe: more processes than cores): the model file, the evaluation's JSON and CSV and the
# prediction folder are byte for byte those of one process; bad input ends every process with one
# clear message and nothing written. Skips (exit 77) when mpirun is missing or tofcli has no --mpi.
# Usage: tofcli_mpi_test.sh path/to/tofcli train|apply|real (train: model files; apply: evaluate, predict,
# bad input; real: real Kinect frames from ../shared/data, skipped when absent)
set -u
CLI="$1"
PART="${2:-train}"
if ! command -v mpirun > /dev/null; then echo "skipped: no mpirun (Debian: openmpi-bin)"; exit 77; fi
if ! "$CLI" train --help | grep -q -- "--mpi" || "$CLI" train /nonexistent --mpi -o /nonexistent/m.tofforest 2>&1 | grep -q "built without MPI"; then
  echo "skipped: this tofcli was built without MPI (CMake option TOF_WITH_MPI off or no MPI found)"; exit 77
fi
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }
MPI=(mpirun --allow-run-as-root --oversubscribe)
export SOURCE_DATE_EPOCH=1766534400  # the same "created", no training time: same data, same bytes
export OMP_NUM_THREADS=1
FAST=(--features texture-0.1 --pool 60 --candidates 30 --depth 6 -q)

if [ "$PART" = real ]; then
  # Real frames: UW RGB-D Object's apple_1 and ball_1 views (5 Kinect frames of 640x480 with object
  # masks), ../shared/data/washington_rgbd_samples, imported as a recording with ground truth.
  UW="$(cd "$(dirname "$0")/../.." && pwd)/../shared/data/washington_rgbd_samples/rgbd-uncropped-dataset"
  if [ ! -d "$UW/apple/apple_1" ]; then echo "skipped: $UW/apple/apple_1 is absent (../shared/data)"; exit 77; fi
  mkdir "$T/uw" && cp "$UW"/apple/apple_1/* "$UW"/ball/ball_1/* "$T/uw/"
  "$CLI" import "$T/uw" --format washington -o "$T/uwrec" > /dev/null 2>&1
  R=(--features texture-depth-0.1 --pool 200 --subsampling 4 -q)
  "$CLI" train "$T/uwrec" "${R[@]}" -o "$T/r1.tofforest" > /dev/null
  "${MPI[@]}" -np 2 "$CLI" train "$T/uwrec" "${R[@]}" --mpi -o "$T/r2.tofforest" > /dev/null 2> "$T/err.txt"; rc=$?
  check "real frames, 2 processes: the model file is byte for byte the single-process one" '[ $rc -eq 0 ] && cmp "$T/r1.tofforest" "$T/r2.tofforest" || { cat "$T/err.txt"; false; }'
  "$CLI" train "$T/uwrec" "${R[@]}" --holdout-every 5 -o "$T/r1h.tofforest" > "$T/r1h.txt"
  "${MPI[@]}" -np 3 "$CLI" train "$T/uwrec" "${R[@]}" --holdout-every 5 --mpi -o "$T/r3h.tofforest" > "$T/r3h.txt" 2> "$T/err.txt"; rc=$?
  check "real frames, 3 processes, a frame held out: byte for byte, the same held-out figures" '[ $rc -eq 0 ] && cmp "$T/r1h.tofforest" "$T/r3h.tofforest" && diff <(grep -v "^trained\|^wrote" "$T/r1h.txt") <(grep -v "^trained\|^wrote" "$T/r3h.txt") || { cat "$T/err.txt"; false; }'
  exit $fail
fi

"$CLI" synth -k object-mix -n 8 -s 9 -o "$T/mix" -q > /dev/null

"$CLI" train "$T/mix" "${FAST[@]}" -o "$T/one.tofforest" > /dev/null
if [ "$PART" = train ]; then
for np in 2 4; do
  "${MPI[@]}" -np $np "$CLI" train "$T/mix" "${FAST[@]}" --mpi -o "$T/np$np.tofforest" > "$T/out$np.txt" 2> "$T/err$np.txt"; rc=$?
  check "train --mpi on $np processes: exit 0" '[ $rc -eq 0 ] || { cat "$T/err$np.txt"; false; }'
  check "train --mpi on $np processes: the model file is byte for byte the single-process one" 'cmp "$T/one.tofforest" "$T/np$np.tofforest"'
  check "train --mpi on $np processes: one summary (rank 0)" '[ $(grep -c "^trained 5 trees on" "$T/out$np.txt") -eq 1 ] && grep -q "($np processes)" "$T/out$np.txt"'
done

# Trees split across groups of processes (each group reads all 8 frames and grows its share of the
# 5 trees): 4 processes in 2 groups of 2, depth first; in 4 groups of 1, breadth first (every level
# of every tree of a group in one message).
"${MPI[@]}" -np 4 "$CLI" train "$T/mix" "${FAST[@]}" --tree-groups 2 --mpi -o "$T/g2.tofforest" > "$T/outg2.txt" 2> "$T/err.txt"; rc=$?
check "4 processes in 2 tree groups: the model file is byte for byte the single-process one" '[ $rc -eq 0 ] && cmp "$T/one.tofforest" "$T/g2.tofforest" && [ $(grep -c "^trained 5 trees on" "$T/outg2.txt") -eq 1 ] || { cat "$T/err.txt"; false; }'
"$CLI" train "$T/mix" "${FAST[@]}" --breadth-first -o "$T/one-bf.tofforest" > /dev/null
"${MPI[@]}" -np 4 "$CLI" train "$T/mix" "${FAST[@]}" --breadth-first --tree-groups 4 --mpi -o "$T/g4.tofforest" > /dev/null 2> "$T/err.txt"; rc=$?
check "4 processes in 4 tree groups, breadth first: byte for byte" '[ $rc -eq 0 ] && cmp "$T/one-bf.tofforest" "$T/g4.tofforest" || { cat "$T/err.txt"; false; }'
"${MPI[@]}" -np 2 "$CLI" train "$T/mix" "${FAST[@]:0:8}" --breadth-first --mpi -o "$T/bf2.tofforest" > /dev/null 2> "$T/err.txt"; rc=$?  # not quiet: the figures
check "2 processes, breadth first: byte for byte, three collectives a tree level (all trees of the level in one message)" '[ $rc -eq 0 ] && cmp "$T/one-bf.tofforest" "$T/bf2.tofforest" && grep -q "tree level 1: 3 collectives" "$T/err.txt" || { cat "$T/err.txt"; false; }'
for mode in reduce-scatter per-node; do
  "${MPI[@]}" -np 3 "$CLI" train "$T/mix" "${FAST[@]}" --breadth-first --mpi-collectives $mode --mpi -o "$T/$mode.tofforest" > /dev/null 2> "$T/err.txt"; rc=$?
  check "--mpi-collectives $mode, 3 processes, breadth first: byte for byte" '[ $rc -eq 0 ] && cmp "$T/one-bf.tofforest" "$T/$mode.tofforest" || { cat "$T/err.txt"; false; }'
done
"${MPI[@]}" -np 2 "$CLI" train "$T/mix" "${FAST[@]}" --mpi-collectives reduce-scatter --mpi -o "$T/rs-df.tofforest" > /dev/null 2> "$T/err.txt"; rc=$?
check "--mpi-collectives reduce-scatter, 2 processes, depth first: byte for byte" '[ $rc -eq 0 ] && cmp "$T/one.tofforest" "$T/rs-df.tofforest" || { cat "$T/err.txt"; false; }'
"${MPI[@]}" -np 2 "$CLI" train "$T/mix" "${FAST[@]}" --tree-groups 3 --mpi -o "$T/bad.tofforest" > /dev/null 2> "$T/err.txt"; rc=$?
check "more tree groups than processes: non-zero, one message, no model" '[ $rc -ne 0 ] && [ $(grep -c "tree-groups 3: at most one group per process (2)" "$T/err.txt") -eq 1 ] && [ ! -e "$T/bad.tofforest" ]'

# Histogram thresholds, breadth first, held-out frames, named classes, three processes (8 frames: 3+3+2,
# the held-out ones split too; the held-out figures in the model come from the summed confusion matrix).
MORE=(--threshold-search histogram --bins 16 --breadth-first --holdout-every 3 --card)
mkdir "$T/a" "$T/b"
"$CLI" train "$T/mix" "${FAST[@]}" "${MORE[@]}" "$T/a/m.md" -o "$T/a/m.tofforest" > "$T/one-h.txt"
"${MPI[@]}" -np 3 "$CLI" train "$T/mix" "${FAST[@]}" "${MORE[@]}" "$T/b/m.md" --mpi -o "$T/b/m.tofforest" > "$T/np3-h.txt" 2> "$T/err.txt"; rc=$?
check "histogram search, breadth first, held out, 3 processes: byte for byte" '[ $rc -eq 0 ] && cmp "$T/a/m.tofforest" "$T/b/m.tofforest" || { cat "$T/err.txt"; false; }'
check "the model card and the printed held-out figures are the single-process ones" 'cmp "$T/a/m.md" "$T/b/m.md" && diff <(grep -v "^trained\|^wrote" "$T/one-h.txt") <(grep -v "^trained\|^wrote" "$T/np3-h.txt")'
exit $fail
fi

# evaluate: the same confusion matrix, figures and files.
"$CLI" evaluate "$T/one.tofforest" "$T/mix" --json "$T/e1.json" --csv "$T/e1.csv" -q > "$T/e1.txt"
"${MPI[@]}" -np 4 "$CLI" evaluate "$T/one.tofforest" "$T/mix" --json "$T/e4.json" --csv "$T/e4.csv" -q --mpi > "$T/e4.txt" 2> "$T/err.txt"; rc=$?
check "evaluate --mpi on 4 processes: the printed figures, JSON and CSV of one process" '[ $rc -eq 0 ] && cmp "$T/e1.txt" "$T/e4.txt" && cmp "$T/e1.json" "$T/e4.json" && cmp "$T/e1.csv" "$T/e4.csv" || { cat "$T/err.txt"; false; }'

# A project (painted labels on frames 1, 3, 4, 6, 7; every 2nd held out): the same model, and the
# same evaluation on its painted frames.
"$CLI" project new "$T/proj" > /dev/null && "$CLI" project add "$T/proj" "$T/mix" > /dev/null
ID=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['recordings'][0]['id'])" "$T/proj/project.json")
mkdir -p "$T/proj/labels/$ID" && for f in 000001 000003 000004 000006 000007; do cp "$T/mix/ground_truth/$f.png" "$T/proj/labels/$ID/"; done
"$CLI" train "$T/proj" "${FAST[@]}" --holdout-every 2 -o "$T/p1.tofforest" > /dev/null
"${MPI[@]}" -np 3 "$CLI" train "$T/proj" "${FAST[@]}" --holdout-every 2 --mpi -o "$T/p3.tofforest" > /dev/null 2> "$T/err.txt"; rc=$?
check "a project's painted labels, 3 processes: byte for byte" '[ $rc -eq 0 ] && cmp "$T/p1.tofforest" "$T/p3.tofforest" || { cat "$T/err.txt"; false; }'
"$CLI" evaluate "$T/p1.tofforest" "$T/proj" -q > "$T/pe1.txt"
"${MPI[@]}" -np 2 "$CLI" evaluate "$T/p1.tofforest" "$T/proj" -q --mpi > "$T/pe2.txt" 2> "$T/err.txt"; rc=$?
check "evaluate --mpi on a project: the single-process figures" '[ $rc -eq 0 ] && cmp "$T/pe1.txt" "$T/pe2.txt" || { cat "$T/err.txt"; false; }'

# predict: the same folder, file for file.
"$CLI" predict "$T/one.tofforest" "$T/mix" -o "$T/p1" -q > /dev/null
"${MPI[@]}" -np 3 "$CLI" predict "$T/one.tofforest" "$T/mix" -o "$T/p3" -q --mpi > "$T/p3.txt" 2> "$T/err.txt"; rc=$?
check "predict --mpi on 3 processes: the folder one process writes, byte for byte" '[ $rc -eq 0 ] && diff -r "$T/p1" "$T/p3" && [ $(ls "$T/p3/labels" | wc -l) -eq 8 ] || { cat "$T/err.txt"; false; }'
check "predict --mpi leaves no staging folder" '[ -z "$(ls -A "$T" | grep partial)" ]'

# Bad input: one message (rank 0's), every process exits non-zero, no model file.
"$CLI" train "$T/mix" "${FAST[@]}" --mpi -o "$T/bad.tofforest" > /dev/null 2> "$T/err.txt"; rc=$?
check "--mpi without mpirun: exit 1, says to start it with mpirun or srun" '[ $rc -eq 1 ] && grep -q "needs an MPI launcher" "$T/err.txt" && [ ! -e "$T/bad.tofforest" ]'
"${MPI[@]}" -np 4 "$CLI" train "$T/mix" "${FAST[@]}" --frames 0-2 --mpi -o "$T/bad.tofforest" > /dev/null 2> "$T/err.txt"; rc=$?
check "fewer frames than processes: non-zero, one message naming both counts" '[ $rc -ne 0 ] && [ $(grep -c "3 training frame(s) for 4 processes" "$T/err.txt") -eq 1 ] && [ ! -e "$T/bad.tofforest" ]'
cp -r "$T/mix" "$T/broken"
rm "$T/broken/depth/000006".*
"${MPI[@]}" -np 2 "$CLI" train "$T/broken" "${FAST[@]}" --mpi -o "$T/bad.tofforest" > /dev/null 2> "$T/err.txt"; rc=$?
check "a process that cannot read its frames: non-zero, its message once, naming the process and the file, no model" '[ $rc -ne 0 ] && [ $(grep -c "process 1 of 2:" "$T/err.txt") -eq 1 ] && grep -q "000006" "$T/err.txt" && [ ! -e "$T/bad.tofforest" ]'
"${MPI[@]}" -np 1 "$CLI" train "$T/mix" "${FAST[@]}" --trees 5 --mpi -o "$T/bad.tofforest" : -np 1 "$CLI" train "$T/mix" "${FAST[@]}" --trees 6 --mpi -o "$T/bad.tofforest" > /dev/null 2> "$T/err.txt"; rc=$?
check "processes started with different arguments: non-zero, one message, no model" '[ $rc -ne 0 ] && [ $(grep -c "started with another program or command line than process 0" "$T/err.txt") -eq 1 ] && [ ! -e "$T/bad.tofforest" ]'

exit $fail
