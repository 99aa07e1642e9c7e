#!/usr/bin/env bash
# Start-up (issue 19): no program loads OpenCV's imgcodecs (GDAL, GDCM, ...), FFmpeg or PCL
# before main; they come with dlopen where an .mkv is read or PCL is the reference. Checks the
# libraries each binary needs, directly and through its dependencies, and prints their number.
# A readelf or ldd that fails (or lists nothing) fails the test instead of passing it vacuously.
set -u -o pipefail
fail=0
[ $# -gt 0 ] || { echo "FAIL: no binaries given"; exit 1; }
for bin in "$@"; do
  if ! needed=$(readelf -d "$bin" | sed -n 's/.*Shared library: \[\(.*\)\]/\1/p') ||
     ! loaded=$(ldd "$bin" | awk '{print $1}'); then
    echo "FAIL: readelf or ldd cannot read $bin"
    fail=1
    continue
  fi
  if ! printf '%s\n' $loaded | grep -q '^libc\.so'; then
    echo "FAIL: $(basename "$bin")'s loaded list has no libc.so: ldd's list is not what this test reads"
    fail=1
  fi
  for bad in libopencv_imgcodecs libavformat libavcodec libavutil libpcl_ libgdal libgdcm; do
    if printf '%s\n' $needed $loaded | grep -q "^$bad"; then
      echo "FAIL: $(basename "$bin") loads $bad at start"
      fail=1
    fi
  done
  echo "$(basename "$bin"): $(printf '%s\n' $needed | wc -l) needed, $(printf '%s\n' $loaded | wc -l) loaded at start"
done
exit $fail
