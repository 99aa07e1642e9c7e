#!/usr/bin/env bash
# The fixture of the .deb tests: CPack makes the package into a folder of its own.
#   make_deb.sh CPACK_CONFIG OUT_DIR
# Exit 77 (skipped) only when dpkg-deb or cpack is absent.
set -euo pipefail
config="$1" out="$2"
for tool in dpkg-deb cpack; do
  command -v "$tool" >/dev/null || { echo "SKIP: $tool not found (Debian's dpkg provides dpkg-deb)"; exit 77; }
done
rm -rf "$out"
start=$(date +%s)
cpack --config "$config" -B "$out" >"$out.log" 2>&1 || { cat "$out.log"; echo "FAIL: cpack" >&2; exit 1; }
deb=$(ls "$out"/*.deb)
echo "packaged $(basename "$deb") ($(du -k "$deb" | cut -f1) KiB) in $(( $(date +%s) - start )) s"
