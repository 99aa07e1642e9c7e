#!/usr/bin/env bash
# Seed corpora for the fuzz targets (fuzz/, docs/reliability.md), into build/fuzz/corpus/<target>/:
# files the synthetic generator and tofcli write (recordings, a project, both kinds of model),
# the targets' own fixtures, small hand-written index files, and the real files of ../shared/data
# when it is there. Everything is made or copied at run time; nothing here is committed.
#   scripts/fuzz-corpus.sh        (after the fuzz targets are built; scripts/fuzz.sh calls it)
# Environment: TOFCLI (default build/ci/app/tofcli/tofcli; without it the synthetic seeds are
# skipped), TOF_SHARED_DATA (default ../shared/data), FUZZ_CORPUS_DIR (default build/fuzz/corpus;
# the folder of seeds made from is beside it), FUZZ_REPLAY (tof_fuzz_replay of the normal build:
# the targets that write their own seeds run through it instead of the libFuzzer programs; the
# CTest fixture fuzz_replay_corpus sets both).
set -euo pipefail
# Which command stopped it (its own output goes to /dev/null): the CTest fixture failed once in
# a session with nothing to say why (docs/reliability.md).
trap 'echo "fuzz-corpus: line $LINENO failed (exit $?): $BASH_COMMAND" >&2' ERR
cd "$(dirname "$0")/.."
root=$PWD
build=build/fuzz
corpus=${FUZZ_CORPUS_DIR:-$build/corpus}
src=$corpus-src
tofcli=${TOFCLI:-build/ci/app/tofcli/tofcli}
data=${TOF_SHARED_DATA:-$root/../shared/data}
rm -rf "$corpus" "$src"
mkdir -p "$corpus" "$src"

# seed TARGET FILE [PREFIX-BYTE]: copies FILE into TARGET's corpus, optionally behind one byte
# (the targets whose first byte picks a mode or a file name).
seed() {
  local target=$1 file=$2 prefix=${3:-}
  [ -f "$file" ] || return 0
  mkdir -p "$corpus/$target"
  local name
  name=$(printf '%s' "$file" | sha1sum | cut -c1-16)
  if [ -n "$prefix" ]; then
    { printf "\\x$(printf %02x "$prefix")"; cat "$file"; } > "$corpus/$target/$name-$prefix"
  else
    cp "$file" "$corpus/$target/$name"
  fi
}
# text TARGET NAME CONTENT [PREFIX-BYTE]: a hand-written seed.
text() {
  local f=$src/hand/$1-$2
  mkdir -p "$src/hand"
  printf '%s' "$3" > "$f"
  seed "$1" "$f" "${4:-}"
}

# The targets' own valid inputs (a recording's frame files, its manifest, a label PNG), and small
# files of the slow readers' formats (k4arecorder .mkv, PCD, the importers' images: a few hundred
# bytes each, where the real files take milliseconds an execution).
for t in frame_streams recording_manifest label_png azure_mkv pcd imported_frame; do
  mkdir -p "$src/empty"
  if [ -n "${FUZZ_REPLAY:-}" ]; then run=("$FUZZ_REPLAY" "$t"); else run=("$build/fuzz/fuzz_$t"); fi
  TOF_FUZZ_SEEDS=$corpus/$t "${run[@]}" -runs=1 "$src/empty" > /dev/null 2>&1 || true
done

# Synthetic data from tofcli.
if [ -x "$tofcli" ]; then
  "$tofcli" synth -o "$src/f32" -k object-mix -n 3 -q --threads 2
  "$tofcli" synth -o "$src/mm16" -k tabletop-objects -n 2 --depth-encoding mm16 -q --threads 2
  "$tofcli" synth -o "$src/views" -k object-views -n 8 -q --threads 2
  "$tofcli" synth -o "$src/board" -k checkerboard -n 2 -q --threads 2
  "$tofcli" project new "$src/project" --classes background,cup,bowl > /dev/null
  "$tofcli" project add "$src/project" "$src/f32" > /dev/null
  "$tofcli" train "$src/f32" -o "$src/model.tofforest" --trees 2 --depth 6 --candidates 50 > /dev/null 2>&1
  "$tofcli" objects train "$src/views" -o "$src/objects.tofobjects" -q --descriptors hod,sd,shape > /dev/null
  "$tofcli" export "$src/f32" --cloud "$src/cloud.pcd" -q > /dev/null
  for r in f32 mm16 views board; do
    seed recording_manifest "$src/$r/recording.json"
    seed class_table "$src/$r/recording.json"
    seed rig "$src/$r/calibration.json"
    seed intrinsics_file "$src/$r/calibration.json" 2
  done
  seed project "$src/project/project.json"
  seed class_table "$src/project/project.json"
  seed pixel_model "$src/model.tofforest"
  seed object_model "$src/objects.tofobjects"
  seed pcd "$src/cloud.pcd"
  for f in "$src"/mm16/depth/000000.png "$src"/f32/depth/000000.tiff "$src"/f32/amplitude/000000.png; do
    seed imported_frame "$f" 2
    seed imported_frame "$f" 4
  done
  seed imported_frame "$src/f32/colour/000000.png" 9
  seed imported_frame "$src/f32/ground_truth/000000.png" 10
  seed label_png "$src/f32/ground_truth/000000.png"
else
  echo "fuzz-corpus: $tofcli not found (build the ci preset): synthetic seeds skipped" >&2
fi

# MATLAB level 5 files as scipy.io.savemat writes them (as YCB-Video's tools did), plain and
# compressed: a YCB-Video -meta.mat and UW RGB-D Scenes boxes (a cell per frame of struct arrays,
# one cell empty). scipy comes with python3-sklearn (scripts/install-deps.sh).
if /usr/bin/python3 -c "import scipy.io" 2> /dev/null; then
  mkdir -p "$src/mat"
  /usr/bin/python3 - "$src/mat" <<'PY'
import sys
import numpy as np
import scipy.io as sio
out = sys.argv[1]
box = np.dtype([(f, "O") for f in ("category", "instance", "top", "bottom", "left", "right")])
def boxes(n):
    a = np.zeros((1, n), dtype=box)
    for i in range(n):
        a[0, i] = ("bowl" if i % 2 else "cap", float(i + 1), 10.0 + i, 40.0 + i, 20.0, 60.0 + i)
    return a
cells = np.empty((1, 3), dtype=object)
cells[0, 0], cells[0, 1], cells[0, 2] = boxes(2), np.zeros((0, 0)), boxes(1)
meta = {"factor_depth": np.array([[10000.0]]), "depths": np.array([[0.8, 1.1]], dtype=np.float32),
        "intrinsic_matrix": np.array([[1066.778, 0, 312.9869], [0, 1067.487, 241.3109], [0, 0, 1]]),
        "cls_indexes": np.array([[1], [4]], dtype=np.uint8)}
for compressed in (False, True):
    sio.savemat(f"{out}/uw_boxes_{int(compressed)}.mat", {"bboxes": cells}, do_compression=compressed)
    sio.savemat(f"{out}/ycb_meta_{int(compressed)}.mat", meta, do_compression=compressed)
PY
  for f in "$src"/mat/*.mat; do seed mat_v5 "$f"; done
else
  echo "fuzz-corpus: scipy not found (python3-scipy): the small .mat seeds skipped" >&2
fi

# Hand-written index files.
text class_file txt $'# value name\n0 background\n1 table\n2 coffee cup\n'
text class_file json '{"0": "background", "1": "table", "2": "cup"}'
text collected_views json '{"format": "tofworkbench.object-views", "version": 1, "views": [{"class": "cup", "recording": "r1", "frame": 3, "source": "marked", "mask": "000000.png"}, {"class": "bowl", "recording": "r1", "frame": 7, "source": "followed", "mask": "000001.png"}]}'
text tum_list txt $'# depth maps\n# file: rgbd_dataset_freiburg1_xyz.bag\n# timestamp filename\n1305031102.160407 depth/1305031102.160407.png\n1305031102.194330 depth/1305031102.194330.png\n1305031102.226738 depth/1305031102.226738.png\n'
text intrinsics_file k $'525.0 0 319.5\n0 525.0 239.5\n0 0 1\n' 0
text intrinsics_file open3d '{"width": 640, "height": 480, "intrinsic_matrix": [525.0, 0, 0, 0, 525.0, 0, 319.5, 239.5, 1]}' 1
text intrinsics_file intr '{"_frame": "phoxi", "_fx": 1105.0, "_fy": 1105.0, "_cx": 258.0, "_cy": 193.0, "_skew": 0.0, "_height": 386, "_width": 516}' 4
text intrinsics_file fxfy '{"fx": 600.0, "fy": 600.0, "cx": 320.0, "cy": 240.0}' 6

# Real files from ../shared/data (copied at run time, never committed).
if [ -d "$data" ]; then
  for f in "$data"/pcl_testdata/milk.pcd "$data"/pcl_testdata/milk_color.pcd "$data"/pcl_testdata/sac_plane_test.pcd \
           "$data"/pcl_testdata/grabber_sequences/pcd/*.pcd; do
    [ "$(stat -c %s "$f" 2>/dev/null || echo 0)" -le 1000000 ] && seed pcd "$f"
  done
  for m in 0 1 2 3 4 5; do seed azure_calibration "$data/azure_kinect_pyk4a/calibration.json" "$m"; done
  seed intrinsics_file "$data/azure_kinect_pyk4a/calibration.json" 2
  seed intrinsics_file "$data/azure_kinect_pyk4a/calibration.json" 10
  seed intrinsics_file "$data/azure_kinect_pyk4a/derived_intrinsics.txt" 0
  seed intrinsics_file "$data/open3d_rgbd_samples/camera_primesense.json" 1
  for f in "$data"/pcl_testdata/grabber_sequences/pclzf/*.xml; do seed intrinsics_file "$f" 3; done
  for f in "$data"/phoxi_clutter_npy/phoxi/*.intr "$data"/kinect2_tof_frame_npy/*.intr; do seed intrinsics_file "$f" 4; done
  seed azure_mkv "$data/azure_kinect_pyk4a/recording.mkv"
  seed mat_v5 "$data/washington_rgbd_samples/rgbd-scenes/table/table_1.mat"
  o=$data/open3d_rgbd_samples/other_formats
  seed imported_frame "$o/NYU_depth.pgm" 0
  seed imported_frame "$o/SUN_depth.png" 1
  seed imported_frame "$o/TUM_depth.png" 3
  seed imported_frame "$data/cleargrasp_d435_exr/d435/000000153-transparent-depth-img.exr" 6
  seed imported_frame "$data/kinect2_tof_frame_npy/ir_0.npy" 5
  seed imported_frame "$o/SUN_color.jpg" 8
  seed imported_frame "$data/cleargrasp_d435_exr/d435/000000123-mask.png" 10
  seed imported_frame "$data/phoxi_clutter_npy/phoxi/segmask_0.png" 10
  uw=$data/washington_rgbd_samples/rgbd-uncropped-dataset/apple/apple_1
  seed imported_frame "$uw/apple_1_1_1_depth.png" 2
  seed imported_frame "$uw/apple_1_1_1_mask.png" 10
  seed label_png "$uw/apple_1_1_1_mask.png"
else
  echo "fuzz-corpus: $data not found: real-data seeds skipped" >&2
fi

# Every target has its folder, also those whose seeds come only from ../shared/data.
mkdir -p "$corpus"/{azure_calibration,azure_mkv,mat_v5}
chmod -R u+w "$corpus"
for d in "$corpus"/*/; do
  printf 'fuzz-corpus: %-20s %3d seeds\n' "$(basename "$d")" "$(find "$d" -type f | wc -l)"
done
