#!/usr/bin/env bash
# The .deb as a user gets it: unpack it into a fresh root (dpkg -x) and run the INSTALLED
# tofcli from there, with no LD_LIBRARY_PATH and no build tree to lean on: --version, then
# synth -> train -> predict on a small recording it makes itself, a segmentation through the PCL
# module the package carries, and the Python module imported from the root (predicting the
# runtime tests' frame, equal to tofcli predict). Also the package's hygiene: Depends, files under
# /usr only, maintainer scripts, compressed man pages, the copyright file.
#   deb_install_test.sh DEB_DIR RUNTIME_DATA WITH_PYTHON
# DEB_DIR holds the package (fixture package_deb); RUNTIME_DATA is tests/runtime's data (fixture
# tof_runtime_data); WITH_PYTHON is 1 when the build made the Python module.
set -euo pipefail
deb_dir="$1" rtdata="$2" with_python="${3:-0}"
command -v dpkg-deb >/dev/null || { echo "SKIP: dpkg-deb not found (Debian: dpkg)"; exit 77; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

start=$(date +%s%N)
elapsed() { local ms=$(( ($(date +%s%N) - start) / 1000000 )); printf '%d.%d s' $((ms / 1000)) $((ms % 1000 / 100)); }
deb=$(ls "$deb_dir"/*.deb)
echo "package: $(basename "$deb")"

# A maintainer a bug report can reach ("Name <user@domain>"), not a placeholder.
maintainer=$(dpkg-deb -f "$deb" Maintainer)
echo "Maintainer: $maintainer"
grep -qE '^[^<>]+ <[^<>@ ]+@[^<>@ ]+\.[a-z]+>$' <<<"$maintainer" || fail "Maintainer is not 'Name <address>': $maintainer"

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
         usr/share/man/man1/tofworkbench.1.gz usr/share/man/man1/tofcli.1.gz \
         usr/share/man/man1/tofcli-train.1.gz usr/share/man/man1/tofcli-predict.1.gz \
         usr/share/bash-completion/completions/tofcli usr/share/doc/tofworkbench/copyright; do
  [ -s "$root/$f" ] || fail "the package has no $f"
done

# Man pages compressed (Debian policy 12.1, lintian's uncompressed-manual-page), each a gzip file
# that renders without groff warnings.
man="$root/usr/share/man/man1"
uncompressed=$(find "$man" -type f ! -name '*.1.gz' -printf '%f ')
[ -z "$uncompressed" ] || fail "man pages not gzip-compressed: $uncompressed"
echo "man pages: $(ls "$man" | wc -l), all .1.gz"
for page in "$man"/*.1.gz; do
  gzip -t "$page" || fail "$(basename "$page") is not a gzip file"
  if command -v groff >/dev/null; then  # groff-base, with man-db
    warnings=$(zcat "$page" | groff -man -Tutf8 -ww -z 2>&1)
    [ -z "$warnings" ] || fail "$(basename "$page"): groff warns: $warnings"
  fi
done

# The copyright file in Debian's machine-readable format (copyright-format 1.0): a header with
# the format URL, a Files: * paragraph naming the licence, and that licence's text; the licence
# is the one tofcli --version names for the project (below).
copyright="$root/usr/share/doc/tofworkbench/copyright"
head -n1 "$copyright" | grep -qx 'Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/' ||
  fail "copyright: the first line is not the copyright-format 1.0 Format field"
licence=$(awk '/^Files: \*$/{f=1} f && /^License: /{print $2; exit}' "$copyright")
[ -n "$licence" ] || fail "copyright: no 'Files: *' paragraph with a License field"
lines=$(awk -v l="$licence" '$0 == "License: " l {n++; if (n == 2) on=1; next} on && /^ /{c++} on && !/^ /{on=0} END{print c+0}' "$copyright")
[ "$lines" -ge 10 ] || fail "copyright: no stand-alone 'License: $licence' paragraph with its text ($lines lines)"
grep -q "Upstream-Contact: $maintainer" "$copyright" || fail "copyright: Upstream-Contact is not the Maintainer"
echo "copyright: $licence, $lines lines of licence text"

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
grep -q "^tofcli [0-9.]* ($licence)$" <<<"$version" || fail "tofcli --version does not name the licence of the copyright file ($licence)"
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


# The Python module from the unpacked root, with Debian's python3: it must be the package's
# (and the runtime library its RPATH finds, the package's too), and predict the runtime tests'
# frame as tofcli predict did (labels, posteriors and entropy bit for bit).
pydir="$root/usr/lib/python3/dist-packages"
if [ "$with_python" = 1 ]; then
  ls "$pydir"/tofworkbench.*.so >/dev/null 2>&1 || fail "the package has no Python module in usr/lib/python3/dist-packages"
  env -u LD_LIBRARY_PATH PYTHONPATH="$pydir" PYTHONDONTWRITEBYTECODE=1 /usr/bin/python3 - "$root" "$rtdata" <<'PY' || fail "the installed Python module"
import sys
import numpy as np
import tofworkbench
root, data = sys.argv[1], sys.argv[2]
assert tofworkbench.__file__.startswith(root + "/usr/lib/python3/dist-packages/"), tofworkbench.__file__
m = tofworkbench.Model(data + "/depth.tofforest", calibration=data + "/rec/calibration.json")
out = m.predict(np.load(data + "/frame/depth.npy"), amplitude=np.load(data + "/frame/amplitude.npy"))
for key in ("labels", "entropy", "posteriors"):  # bit for bit (entropy is NaN where there is no depth)
    want = np.load(data + "/pred-depth/" + key + ".npy")
    got = out[key]
    assert got.dtype == want.dtype and got.shape == want.shape, (key, got.dtype, got.shape, want.dtype, want.shape)
    assert np.array_equal(got.view(np.uint8), want.view(np.uint8)), key + " differ from tofcli predict's"
runtime = [l.split()[-1] for l in open("/proc/self/maps") if "libtof_runtime.so" in l]
assert runtime and all(p.startswith(root + "/usr/lib/") for p in runtime), runtime
print("python: tofworkbench from the package, %s labels, posteriors and entropy as tofcli predict's; runtime %s"
      % ("x".join(map(str, out["labels"].shape)), runtime[0][len(root):]))
PY
else
  echo "SKIP (Python part): the build made no Python module (pybind11 or Python headers not found)"
  ! ls "$pydir"/tofworkbench.*.so >/dev/null 2>&1 || fail "a Python module is packaged although the build made none"
fi

echo "installed tofcli: synth, train, predict done; $(elapsed) in all"
