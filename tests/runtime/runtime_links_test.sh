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
  echo "$(basename "$bin"): NEEDED $(echo $needed | tr '\n' ' '); $(ldd "$bin" | wc -l) libraries loaded in all; $(stat -L -c %s "$bin") bytes"
done
# The library's dynamic table: the API only (tof::runtime:: and the tof_* C functions), none of
# core's or OpenCV's symbols (core's archive members are linked with --exclude-libs ALL).
lib="$1"
leaked=$(nm -D --defined-only -C "$lib" | cut -d' ' -f3- | grep -E '(^|[ <(])(tof|cv|tbb|Eigen|nlohmann)::' | grep -vE '^(typeinfo (name )?for |vtable for )?tof::runtime::' || true)
if [ -n "$leaked" ]; then echo "FAIL: $(basename "$lib") exports more than its API:"; echo "$leaked" | head; fail=1; fi
echo "$(basename "$lib"): $(nm -D --defined-only "$lib" | grep -c -E ' (T|W|V|D|B) (tof_|_ZN3tof7runtime|_ZT[ISV]N3tof7runtime)') API symbols exported"
exit $fail
