#!/usr/bin/env bash
# Builds Debian's own oneTBB (the source of the libtbb12 installed here, same version and patches)
# with ThreadSanitizer, for the tsan runs (scripts/check-sanitizers.sh tsan, docs/reliability.md).
# Debian's libtbb.so.12 is not built with TSan, so TSan cannot see how a parallel_for hands its
# pieces to the worker threads and reports every loop as a race; with this library first on
# LD_LIBRARY_PATH (same soname, same ABI) TSan sees TBB's synchronisation and checks the loop
# bodies on every CPU.
#   scripts/sanitizers/build-tbb-tsan.sh [OUT]   (default OUT: build/tbb-tsan)
# Writes OUT/lib/libtbb.so.12 and OUT/VERSION (the Debian version built); does nothing when
# OUT/VERSION already names the installed version. The source comes from Debian's archive through
# apt with a source list of its own (OUT/apt), so the machine's apt configuration is not touched.
set -euo pipefail
out=$(realpath -m "${1:-build/tbb-tsan}")  # (relative to where it is called from)
cd "$(dirname "$0")/../.."
pkg="libtbb12:$(dpkg --print-architecture)"
version=$(dpkg-query -W -f='${source:Version}' "$pkg" 2> /dev/null) ||
  { echo "build-tbb-tsan: $pkg is not installed (scripts/install-deps.sh installs it)" >&2; exit 2; }
source_pkg=$(dpkg-query -W -f='${source:Package}' "$pkg")
if [ -f "$out/VERSION" ] && [ "$(cat "$out/VERSION")" = "$source_pkg $version" ] && [ -f "$out/lib/libtbb.so.12" ]; then
  echo "build-tbb-tsan: $out has $source_pkg $version with TSan"
  exit 0
fi
rm -rf "$out/lib" "$out/VERSION"
mkdir -p "$out/apt/lists/partial" "$out/apt/cache/archives/partial"
codename=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
[ -n "$codename" ] || { echo "build-tbb-tsan: /etc/os-release names no VERSION_CODENAME (a Debian release)" >&2; exit 2; }
cat > "$out/apt/sources.list" << EOF
deb-src http://deb.debian.org/debian $codename main
deb-src http://deb.debian.org/debian $codename-updates main
deb-src http://deb.debian.org/debian-security $codename-security main
EOF
apt_opts=(-o "Dir::Etc::SourceList=$out/apt/sources.list" -o Dir::Etc::SourceParts=/dev/null
  -o "Dir::State::Lists=$out/apt/lists" -o "Dir::Cache=$out/apt/cache" -o Debug::NoLocking=1 -o APT::Sandbox::User=root)
echo "build-tbb-tsan: fetching the source of $source_pkg $version from Debian's archive"
apt-get "${apt_opts[@]}" -q update > "$out/apt/update.log" 2>&1 ||
  { echo "build-tbb-tsan: apt-get update of the deb-src lists failed, see $out/apt/update.log" >&2; exit 1; }
rm -rf "$out/src" && mkdir -p "$out/src"
(cd "$out/src" && apt-get "${apt_opts[@]}" -q source --download-only "$source_pkg=$version" > ../apt/source.log 2>&1) ||
  { echo "build-tbb-tsan: apt-get source $source_pkg=$version failed, see $out/apt/source.log" >&2; exit 1; }
(cd "$out/src" && dpkg-source -x ./*.dsc tree > ../apt/extract.log 2>&1) ||
  { echo "build-tbb-tsan: dpkg-source could not unpack the source, see $out/apt/extract.log" >&2; exit 1; }
echo "build-tbb-tsan: building libtbb with -fsanitize=thread"
cmake -S "$out/src/tree" -B "$out/src/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_SANITIZE=thread \
  -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF -DTBB4PY_BUILD=OFF > "$out/src/configure.log" 2>&1 ||
  { echo "build-tbb-tsan: configuring oneTBB failed, see $out/src/configure.log" >&2; exit 1; }
cmake --build "$out/src/build" --target tbb -j "${SAN_JOBS:-2}" > "$out/src/build.log" 2>&1 ||
  { echo "build-tbb-tsan: building oneTBB failed, see $out/src/build.log" >&2; exit 1; }
lib=$(find "$out/src/build" -name 'libtbb.so.12*' -type f -print -quit)
[ -n "$lib" ] && nm -D "$lib" | grep __tsan_func_entry > /dev/null ||
  { echo "build-tbb-tsan: the library built (${lib:-none}) is not instrumented with TSan" >&2; exit 1; }
# The check that TSan now sees TBB's hand-offs and still finds a loop body's race
# (scripts/sanitizers/tbb_tsan_probe.cpp, built with the compiler the project's build uses); a
# library that fails it is not used.
mkdir -p "$out/probe/lib"
cp "$lib" "$out/probe/lib/libtbb.so.12"
"${CXX:-g++}" -std=c++17 -O1 -g -fsanitize=thread scripts/sanitizers/tbb_tsan_probe.cpp -o "$out/probe/tbb_tsan_probe" -ltbb ||
  { echo "build-tbb-tsan: the probe scripts/sanitizers/tbb_tsan_probe.cpp did not build" >&2; exit 1; }
rm -f "$out"/probe/report-*
probe() { LD_LIBRARY_PATH="$out/probe/lib" TSAN_OPTIONS="exitcode=66:log_path=$out/probe/report-$1" "$out/probe/tbb_tsan_probe" "$1" > /dev/null; }
rc=0 && probe clean || rc=$?
[ "$rc" = 0 ] || {
  echo "build-tbb-tsan: the race-free probe ended with code $rc with this library (66: TSan reported a race; see $out/probe): not used" >&2
  exit 1
}
rc=0 && probe racy || rc=$?
[ "$rc" = 66 ] && cat "$out"/probe/report-racy.* 2> /dev/null | grep -A3 "WARNING: ThreadSanitizer: data race" | grep "tbb_tsan_probe.cpp" > /dev/null || {
  echo "build-tbb-tsan: TSan did not report the race planted in the probe (code $rc) with this library: not used" >&2
  exit 1
}
mkdir -p "$out/lib"
cp "$out/probe/lib/libtbb.so.12" "$out/lib/libtbb.so.12"
echo "$source_pkg $version" > "$out/VERSION"
echo "build-tbb-tsan: $out/lib/libtbb.so.12 ($source_pkg $version, TSan)"
