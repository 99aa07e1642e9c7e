#!/usr/bin/env bash
# The .deb as a user gets it: build it with CPack, unpack it into a fresh root (dpkg -x) and
# run the INSTALLED tofcli from there, with no LD_LIBRARY_PATH and no build tree to lean on:
# --version, then synth -> train -> predict on a small recording it makes itself.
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
grep -q "^tofcli " <<<"$version" || fail "tofcli --version printed no version"

data="$tmp/data"
run synth -o "$data/rec" -k object-mix -n 3 --seed 7 -q || fail "tofcli synth"
run train "$data/rec" --features depth-0.07 --trees 2 --depth 6 --candidates 50 --pool 200 \
  -o "$data/m.tofforest" -q || fail "tofcli train"
[ -s "$data/m.tofforest" ] || fail "tofcli train wrote no model"
run predict "$data/m.tofforest" "$data/rec" -o "$data/pred" -q || fail "tofcli predict"
for f in labels/000000.png labels/000002.png entropy/000002.npy posteriors/000002.npy; do
  [ -s "$data/pred/$f" ] || fail "tofcli predict wrote no $f"
done
echo "installed tofcli: synth, train, predict done; $(elapsed) in all"
