#!/usr/bin/env bash
# Regenerates the user guide's screenshots (docs/guide/images/*.png) with the workbench itself:
# builds tof_guide_screenshots (tests/app/guide_screenshots.cpp, not part of the test suite) and
# runs it under Xvfb on the demo project and ../shared/data, then shrinks the PNGs. It prints
# what each picture shows (import plan, calibration parameters, evaluation figures, the model
# card): when a picture changes, read it and the log, and fix the chapter's text to match.
# Takes a few minutes. Usage: scripts/guide-screenshots.sh [build-dir]   (default build/ci)
# Environment: TOF_GUIDE_DISPLAY (default :77) the Xvfb display to use; TOF_GUIDE_LANG (default en)
# the workbench's language (de: the same pictures in German, to look at the translation) and
# TOF_GUIDE_IMAGES (default docs/guide/images) where they go.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/ci}
images=${TOF_GUIDE_IMAGES:-$root/docs/guide/images}
lang=${TOF_GUIDE_LANG:-en}
display=${TOF_GUIDE_DISPLAY:-:77}

cmake --build "$build" --target tof_guide_screenshots
Xvfb "$display" -screen 0 1600x1000x24 -nolisten tcp > /dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb 2> /dev/null || true' EXIT
sleep 1
log=$build/guide-screenshots.log
mkdir -p "$images"
DISPLAY=$display TOF_GUIDE_IMAGES=$images TOFWORKBENCH_LANG=$lang LANG=C.UTF-8 \
  "$build/tests/tof_guide_screenshots" 2>&1 | tee "$log"
# Smaller files for the repository: 8-bit palette where it loses nothing visible.
if command -v convert > /dev/null; then
  for f in "$images"/*.png; do convert "$f" -strip -colors 256 PNG8:"$f.tmp" && mv "$f.tmp" "$f"; done
fi
ls -l "$images"
echo "log: $log"
