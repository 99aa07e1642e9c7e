#!/usr/bin/env bash
# Data the runtime tests share (a CTest fixture): the demo project's recording, two models trained
# on it by tofcli, tofcli predict's output for a held-out frame, and that frame as .npy arrays.
#   make_runtime_data.sh TOFCLI DATA_TOOL OUTDIR
# The recording is `tofcli synth -k object-mix -s 7`: the generator and seed of the demo project's
# tabletop recording (core/synth/demo_project.cpp), whose first frames are these, byte for byte;
# three frames instead of the demo's 32 keep the fixture at a few seconds.
set -euo pipefail
CLI="$1" TOOL="$2" OUT="$3"
rm -rf "$OUT"
mkdir -p "$OUT/frame"
"$CLI" synth -k object-mix -n 3 -s 7 -o "$OUT/rec" -q > /dev/null
# colour: the default features (texture + shape + FPFH); depth: shape and FPFH only.
"$CLI" train "$OUT/rec" --frames 0-1 --pool 200 --candidates 100 --trees 3 -q -o "$OUT/colour.tofforest" > /dev/null
"$CLI" train "$OUT/rec" --frames 0-1 --features depth-0.07 --pool 200 --candidates 100 --trees 3 -q -o "$OUT/depth.tofforest" > /dev/null
for m in colour depth; do
  "$CLI" predict "$OUT/$m.tofforest" "$OUT/rec" --frames 2 -q -o "$OUT/pred-$m" > /dev/null
  "$TOOL" labels "$OUT/pred-$m/labels/000002.png" "$OUT/pred-$m/labels.npy"
  cp "$OUT/pred-$m/posteriors/000002.npy" "$OUT/pred-$m/posteriors.npy"
  cp "$OUT/pred-$m/entropy/000002.npy" "$OUT/pred-$m/entropy.npy"
done
"$TOOL" frame "$OUT/rec" 2 "$OUT/frame"
# A Kinect-sized frame (640x480 ToF), where the large-frame geometry applies (surface and FPFH on
# lattices, the classified grid): trained on frame 0, frame 1 predicted.
mkdir -p "$OUT/frame-large"
"$CLI" synth -k object-mix -n 2 -s 7 --tof-size 640x480 -o "$OUT/rec-large" -q > /dev/null
"$CLI" train "$OUT/rec-large" --frames 0 --pool 200 --candidates 100 --trees 3 -q -o "$OUT/large.tofforest" > /dev/null
"$CLI" predict "$OUT/large.tofforest" "$OUT/rec-large" --frames 1 -q -o "$OUT/pred-large" > /dev/null
"$TOOL" labels "$OUT/pred-large/labels/000001.png" "$OUT/pred-large/labels.npy"
cp "$OUT/pred-large/posteriors/000001.npy" "$OUT/pred-large/posteriors.npy"
cp "$OUT/pred-large/entropy/000001.npy" "$OUT/pred-large/entropy.npy"
"$TOOL" frame "$OUT/rec-large" 1 "$OUT/frame-large"
# A model file from a newer ToF Workbench: the same content under format version 2 (the digest
# covers the content only, so only the version can be what is refused).
python3 - "$OUT/colour.tofforest" "$OUT/newer.tofforest" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
doc["version"] = 2
json.dump(doc, open(sys.argv[2], "w"))
PY
echo "runtime test data in $OUT"
