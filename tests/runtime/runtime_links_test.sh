#!/usr/bin/env bash
# What the runtime library (and the Python module) load: exactly OpenCV core/imgproc, TBB and
# xxhash besides the C/C++ runtime; nothing of Qt, VTK, PCL or OpenCV's imgcodecs, even
# indirectly. Usage: runtime_links_test.sh libtof_runtime.so [more binaries...]
set -u
fail=0
allowed='^(libopencv_core\.so|libopencv_imgproc\.so|libtbb\.so|libxxhash\.so|libstdc\+\+\.so|libm\.so|libgcc_s\.so|libc\.so|ld-linux-x86-64\.so|libtof_runtime\.so)'
for bin in "$@"; do
  needed=$(readelf -d "$bin" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
  for lib in $needed; do
    if ! [[ "$lib" =~ $allowed ]]; then echo "FAIL: $(basename "$bin") needs $lib"; fail=1; fi
  done
  if ldd "$bin" | grep -E -i 'libQt|libvtk|libpcl|imgcodecs|not found'; then
    echo "FAIL: $(basename "$bin") loads the above"; fail=1
  fi
  echo "$(basename "$bin"): NEEDED $(echo $needed | tr '\n' ' '); $(ldd "$bin" | wc -l) libraries loaded in all; $(stat -c %s "$bin") bytes"
done
exit $fail
