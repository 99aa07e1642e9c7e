#!/usr/bin/env bash
# The .deb as a user gets it: build it with CPack, unpack it into a fresh root (dpkg -x) and
# run the INSTALLED tofcli from there, with no LD_LIBRARY_PATH and no build tree to lean on:
# --version, then synth -> train -> predict on a small recording it makes itself, and a
# segmentation through the PCL module the package carries.
#   deb_install_test.sh CPACK_CONFIG
# Exit 77 (skipped) only when dpkg-deb is absent.
set -euo pipefail
config="$1"
for tool in dpkg-deb cpack; do
  command -v "$tool" >/dev/null || { echo "SKIP: $tool not found (Debian's dpkg provides dpkg-deb)"; exit 77; }
done

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

start=$(date +%s%N)
elapsed() { local ms=$(( ($(date +%s%N) - start) / 1000000 )); printf '%d.%d s' $((ms / 1000)) $((ms % 1000 / 100)); }
cpack --config "$config" -B "$tmp/pkg" >"$tmp/cpack.log" 2>&1 || { cat "$tmp/cpack.log"; fail "cpack"; }
deb=$(ls "$tmp"/pkg/*.deb)
echo "packaged $(basename "$deb") in $(elapsed)"

# The Depends line comes from dpkg-shlibdeps: it must name the libraries the programs link.
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for lib in libc6 libstdc++6 libtbb12 libopencv-core406 libqt6widgets6; do
  grep -q "$lib" <<<"$depends" || fail "Depends does not name $lib"
done

# Everything under /usr, no conffiles, and maintainer scripts (CPack's, for the module under
# usr/lib) that only run ldconfig: installing it over an older one replaces program files
# only, never a user's settings or projects.
outside=$(dpkg-deb -c "$deb" | awk '{print $6}' | grep -vE '^\./(usr/.*)?$' || true)
[ -z "$outside" ] || fail "the package installs outside /usr: $outside"
dpkg-deb -e "$deb" "$tmp/control"
extra=$(cd "$tmp/control" && ls | grep -vxE 'control|md5sums|postinst|postrm' || true)
[ -z "$extra" ] || fail "unexpected control files: $extra"
for script in postinst postrm; do
  [ -f "$tmp/control/$script" ] || continue
  other=$(grep -vE '^(#!/bin/sh|set -e|if \[ "\$1" = "(configure|remove)" \]; then|fi|[[:space:]]*ldconfig|)$' "$tmp/control/$script" || true)
  [ -z "$other" ] || fail "$script does more than ldconfig: $other"
done

root="$tmp/root"
dpkg-deb -x "$deb" "$root"
for f in usr/bin/tofcli usr/bin/tofworkbench usr/lib/tofworkbench/libtof_pcl_peers.so \
         usr/share/applications/tofworkbench.desktop \
         usr/share/metainfo/org.tofworkbench.tofworkbench.metainfo.xml \
         usr/share/icons/hicolor/scalable/apps/tofworkbench.svg \
         usr/share/icons/hicolor/48x48/apps/tofworkbench.png \
         usr/share/icons/hicolor/256x256/apps/tofworkbench.png \
         usr/share/man/man1/tofworkbench.1 usr/share/man/man1/tofcli.1 \
         usr/share/man/man1/tofcli-train.1 usr/share/man/man1/tofcli-predict.1 \
         usr/share/bash-completion/completions/tofcli; do
  [ -s "$root/$f" ] || fail "the package has no $f"
done
echo "man pages: $(ls "$root/usr/share/man/man1" | wc -l)"
if command -v groff >/dev/null; then  # groff-base, with man-db
  for page in "$root"/usr/share/man/man1/*.1; do
    warnings=$(groff -man -Tutf8 -ww -z "$page" 2>&1)
    [ -z "$warnings" ] || fail "$(basename "$page"): groff warns: $warnings"
  done
fi

# Every installed ELF finds its libraries on the system, and none brings Qt5 in.
while IFS= read -r elf; do
  deps=$(env -u LD_LIBRARY_PATH ldd "$elf")
  ! grep -q "not found" <<<"$deps" || { echo "$deps"; fail "$elf: a library is missing"; }
  ! grep -q "libQt5" <<<"$deps" || fail "$elf links Qt5"
done < <(find "$root/usr" -type f \( -path '*/bin/*' -o -name '*.so' \))

cli="$root/usr/bin/tofcli"
run() { env -u LD_LIBRARY_PATH -u TOF_MODULE_DIR "$cli" "$@"; }
version=$(run --version) || fail "tofcli --version"
echo "$version"
for want in "^tofcli [0-9]" "^commit " "OpenCV [0-9]" "Eigen [0-9]" "oneTBB [0-9]" "PCL [0-9]"; do
  grep -qE "$want" <<<"$version" || fail "tofcli --version has no line matching '$want'"
done
env -u LD_LIBRARY_PATH "$root/usr/bin/tofworkbench" --version | grep -q "^tofworkbench [0-9]" || fail "tofworkbench --version"

data="$tmp/data"
run synth -o "$data/rec" -k object-mix -n 3 --seed 7 -q || fail "tofcli synth"
run train "$data/rec" --features depth-0.07 --trees 2 --depth 6 --candidates 50 --pool 200 \
  -o "$data/m.tofforest" -q || fail "tofcli train"
[ -s "$data/m.tofforest" ] || fail "tofcli train wrote no model"
run predict "$data/m.tofforest" "$data/rec" -o "$data/pred" -q || fail "tofcli predict"
for f in labels/000000.png labels/000002.png entropy/000002.npy posteriors/000002.npy; do
  [ -s "$data/pred/$f" ] || fail "tofcli predict wrote no $f"
done
# The PCL module is the package's own (lib/tofworkbench beside bin/), not the build tree's.
run synth -o "$data/table" -k tabletop-objects -n 1 -q || fail "tofcli synth -k tabletop-objects"
LD_DEBUG=files run objects segment "$data/table" --json "$data/objects.json" --plane pcl-ransac \
  >"$tmp/segment.log" 2>&1 || { cat "$tmp/segment.log"; fail "tofcli objects segment --plane pcl-ransac"; }
[ -s "$data/objects.json" ] || fail "tofcli objects segment wrote no JSON"
grep -q "file=$root/usr/lib/tofworkbench/libtof_pcl_peers.so" "$tmp/segment.log" ||
  fail "the PCL module was not loaded from the package ($(grep -o 'file=[^ ]*pcl_peers[^ ]*' "$tmp/segment.log" | head -n1))"

echo "installed tofcli: synth, train, predict done; $(elapsed) in all"
