#!/usr/bin/env bash
# The runtime as an outside project meets it: install the "runtime" component to a temporary
# prefix, configure and build examples/ against it with find_package(ToFWorkbench), run the C++
# example on a frame (bit-equal to tofcli predict) and the C example on a synthetic wall.
# With WITH_PYTHON 1, also the Python module from the same prefix.
#   install_example_test.sh BUILD_DIR SOURCE_DIR DATA_DIR WITH_PYTHON
set -u
BUILD="$1" SRC="$2" DATA="$3" WITH_PYTHON="${4:-0}"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }

check "cmake --install --component runtime" 'cmake --install "$BUILD" --prefix "$T/prefix" --component runtime > "$T/install.txt"'
check "the package has the library, both headers, config and version file" \
  'ls "$T"/prefix/lib*/libtof_runtime.so.0 "$T"/prefix/include/tof/runtime.hpp "$T"/prefix/include/tof/runtime.h "$T"/prefix/lib*/cmake/ToFWorkbench/ToFWorkbenchConfigVersion.cmake > /dev/null'
check "examples configure from the installed package" \
  'cmake -S "$SRC/examples" -B "$T/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$T/prefix" > "$T/configure.txt" 2>&1 || { cat "$T/configure.txt"; false; }'
check "examples build" 'cmake --build "$T/build" > "$T/build.txt" 2>&1 || { cat "$T/build.txt"; false; }'
mkdir -p "$T/v"
printf 'cmake_minimum_required(VERSION 3.16)\nproject(v LANGUAGES CXX)\nfind_package(ToFWorkbench 0.2 REQUIRED)\n' > "$T/v/CMakeLists.txt"
check "find_package(ToFWorkbench 0.2) refuses 0.1 (same minor version only)" \
  '! cmake -S "$T/v" -B "$T/vb" -DCMAKE_PREFIX_PATH="$T/prefix" > "$T/v.txt" 2>&1 && grep -q "0.1.0" "$T/v.txt"'
"$T/build/tof_predict_frame" "$DATA/colour.tofforest" "$DATA/rec/calibration.json" "$DATA/frame" "$DATA/pred-colour" > "$T/out.txt" 2>&1; rc=$?
cat "$T/out.txt"
check "C++ example: bit-equal to tofcli predict" '[ $rc -eq 0 ] && grep -q "labels yes, posteriors yes, entropy yes" "$T/out.txt"'
"$T/build/tof_predict_plane" "$DATA/depth.tofforest" "$DATA/rec/calibration.json" > "$T/plane.txt" 2>&1; rc=$?
cat "$T/plane.txt"
check "C example: a wall classified" '[ $rc -eq 0 ] && grep -q "176x144, 4 classes" "$T/plane.txt"'
"$T/build/tof_predict_plane" "$DATA/newer.tofforest" "$DATA/rec/calibration.json" > "$T/newer.txt" 2>&1; rc=$?
check "C example: a newer model file is refused naming both versions" '[ $rc -eq 1 ] && grep -q "version 2; this build reads up to 1" "$T/newer.txt"'
# The Python module from the same prefix: it finds the runtime library through its RPATH.
[ "$WITH_PYTHON" = 1 ] || exit $fail
check "cmake --install --component python" 'cmake --install "$BUILD" --prefix "$T/prefix" --component python > /dev/null && ls "$T"/prefix/lib/python3/dist-packages/tofworkbench.*.so > /dev/null'
check "the installed Python module predicts, bit-equal labels" 'env -u LD_LIBRARY_PATH PYTHONPATH="$T/prefix/lib/python3/dist-packages" /usr/bin/python3 -c "
import sys, numpy as np, tofworkbench as t
assert t.__file__.startswith(sys.argv[1]), t.__file__
m = t.Model(sys.argv[2] + \"/depth.tofforest\", calibration=sys.argv[2] + \"/rec/calibration.json\")
out = m.predict(np.load(sys.argv[2] + \"/frame/depth.npy\"), amplitude=np.load(sys.argv[2] + \"/frame/amplitude.npy\"))
assert np.array_equal(out[\"labels\"], np.load(sys.argv[2] + \"/pred-depth/labels.npy\"))
" "$T/prefix" "$DATA"'
exit $fail
