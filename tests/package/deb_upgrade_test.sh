#!/usr/bin/env bash
# Installing the .deb over an older one: dpkg itself installs an older version and then this one
# into a fresh root (dpkg --root, its own package database, the maintainer scripts run chrooted
# there), with a user's settings and project in that root's home. Then:
#   - dpkg lists this version, and the file only the older one shipped is gone (a real upgrade);
#   - the user's settings and project are byte for byte as they were;
#   - the upgraded tofcli runs (--version names this version) and reads the project.
#   deb_upgrade_test.sh DEB_DIR
# The older package is this one repacked (dpkg-deb -R / -b): version 0.0.1, its tofcli a script
# that says so, and one file of its own. Needs root (chroot); exit 77 (skipped) without it.
set -euo pipefail
deb_dir="$1"
fail() { echo "FAIL: $*" >&2; exit 1; }
[ "$(id -u)" = 0 ] || { echo "SKIP: needs root (dpkg --root runs the maintainer scripts in a chroot)"; exit 77; }
for tool in dpkg dpkg-deb dpkg-query chroot ldd; do
  command -v "$tool" >/dev/null || { echo "SKIP: $tool not found"; exit 77; }
done
deb=$(ls "$deb_dir"/*.deb)
version=$(dpkg-deb -f "$deb" Version)
old_version=0.0.1
dpkg --compare-versions "$old_version" lt "$version" || fail "$old_version is not older than $version"

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
start=$(date +%s%N)
elapsed() { local ms=$(( ($(date +%s%N) - start) / 1000000 )); printf '%d.%d s' $((ms / 1000)) $((ms % 1000 / 100)); }

# The fresh root: what the maintainer scripts need (/bin/sh, ldconfig) and an empty dpkg database
# that knows the packages this one depends on as the host has them (dpkg checks Depends against
# it; the programs run with the host's libraries).
root="$tmp/root"
mkdir -p "$root"/{bin,sbin,etc,tmp,var/lib/dpkg/info,var/lib/dpkg/updates,var/lib/dpkg/triggers}
copy_program() {  # HOST_PATH ROOT_PATH: the program and the libraries it loads
  cp "$1" "$root/$2"
  { ldd "$1" 2>/dev/null || true; } | { grep -oE '/[^ ]+\.so[^ ]*' || true; } | while read -r lib; do
    mkdir -p "$root/$(dirname "$lib")"
    cp -L "$lib" "$root/$lib"
  done
}
copy_program "$(readlink -f /bin/sh)" bin/sh
copy_program "$(command -v ldconfig)" sbin/ldconfig
: >"$root/var/lib/dpkg/status"
arch=$(dpkg --print-architecture)
dpkg-deb -f "$deb" Depends | tr ',' '\n' | sed -E 's/^ *([^ (]+).*/\1/' | while read -r dep; do
  dpkg-query -s "$dep" >>"$root/var/lib/dpkg/status" 2>/dev/null || fail "the host has no $dep installed"
  echo >>"$root/var/lib/dpkg/status"
  if [ "$(dpkg-query -W -f='${Multi-Arch}' "$dep")" = same ]; then : >"$root/var/lib/dpkg/info/$dep:$arch.list"
  else : >"$root/var/lib/dpkg/info/$dep.list"; fi
done
in_root() { dpkg --root="$root" "$@"; }

# The older package.
dpkg-deb -R "$deb" "$tmp/old"
sed -i "s/^Version: .*/Version: $old_version/" "$tmp/old/DEBIAN/control"
printf '#!/bin/sh\necho "tofcli %s"\n' "$old_version" >"$tmp/old/usr/bin/tofcli"
echo "Only ToF Workbench $old_version shipped this file." >"$tmp/old/usr/share/doc/tofworkbench/OLD-VERSION"
(cd "$tmp/old" && find usr -type f -print0 | sort -z | xargs -0 md5sum >DEBIAN/md5sums)
dpkg-deb --root-owner-group -Zgzip -z1 -b "$tmp/old" "$tmp/tofworkbench_${old_version}.deb" >/dev/null

in_root -i "$tmp/tofworkbench_${old_version}.deb" >"$tmp/install-old.log" 2>&1 || { cat "$tmp/install-old.log"; fail "dpkg -i of $old_version"; }
installed() { dpkg-query --admindir="$root/var/lib/dpkg" -W -f='${Version} ${Status}' tofworkbench; }
[ "$(installed)" = "$old_version install ok installed" ] || fail "after installing $old_version dpkg says: $(installed)"
[ "$("$root/usr/bin/tofcli" --version)" = "tofcli $old_version" ] || fail "the older tofcli is not in place"
! grep -qi "warning\|error" "$tmp/install-old.log" || { cat "$tmp/install-old.log"; fail "dpkg warned installing $old_version"; }
echo "installed $old_version into a fresh root"

# The user's settings (the workbench's QSettings file) and a project with a recording, made by
# this version's tofcli from an unpacked copy.
home="$root/home/user"
config="$home/.config/ToFWorkbench/tofworkbench.conf"
project="$home/projects/table"
mkdir -p "$(dirname "$config")"
printf '[General]\nrecentProjects=%s\n\n[frames]\nmemoryLimitMiB=4096\n' "/home/user/projects/table" >"$config"
dpkg-deb -x "$deb" "$tmp/x"
cli="$tmp/x/usr/bin/tofcli"
env -u LD_LIBRARY_PATH "$cli" synth -o "$home/recordings/table" -k object-mix -n 1 --seed 3 -q >/dev/null || fail "tofcli synth"
env -u LD_LIBRARY_PATH "$cli" project new "$project" --classes background,cup,bowl >/dev/null || fail "tofcli project new"
env -u LD_LIBRARY_PATH "$cli" project add "$project" "$home/recordings/table" >/dev/null || fail "tofcli project add"
snapshot() { (cd "$home" && find . -print0 | sort -z | xargs -0 stat -c '%n %s %Y %a' && find . -type f -print0 | sort -z | xargs -0 sha256sum); }
snapshot >"$tmp/home.before"
echo "user files: $(find "$home" -type f | wc -l) (settings, project, recording)"

# The upgrade.
in_root -i "$deb" >"$tmp/upgrade.log" 2>&1 || { cat "$tmp/upgrade.log"; fail "dpkg -i of $version over $old_version"; }
! grep -qi "warning\|error" "$tmp/upgrade.log" || { cat "$tmp/upgrade.log"; fail "dpkg warned upgrading"; }
grep -q "Unpacking tofworkbench ($version) over ($old_version)" "$tmp/upgrade.log" || { cat "$tmp/upgrade.log"; fail "dpkg did not upgrade from $old_version"; }
[ "$(installed)" = "$version install ok installed" ] || fail "after the upgrade dpkg says: $(installed)"
[ ! -e "$root/usr/share/doc/tofworkbench/OLD-VERSION" ] || fail "the file only $old_version shipped is still there"
cmp -s "$root/usr/bin/tofcli" "$tmp/x/usr/bin/tofcli" || fail "usr/bin/tofcli is not this version's"

snapshot >"$tmp/home.after"
diff "$tmp/home.before" "$tmp/home.after" || fail "the upgrade changed the user's settings or project"
echo "user files untouched: $(grep -c '^[0-9a-f]\{64\} ' "$tmp/home.after") files, same bytes, sizes, times and modes"

new=$(env -u LD_LIBRARY_PATH -u TOF_MODULE_DIR "$root/usr/bin/tofcli" --version) || fail "the upgraded tofcli --version"
head -n1 <<<"$new" | grep -qE "^tofcli $version( |$)" || fail "the upgraded tofcli says: $(head -n1 <<<"$new")"
listed=$(env -u LD_LIBRARY_PATH "$root/usr/bin/tofcli" project list "$project") || fail "the upgraded tofcli project list"
grep -q "table" <<<"$listed" || { echo "$listed"; fail "the project does not list its recording"; }
echo "$(head -n1 <<<"$new") runs and reads the project; $old_version -> $version in $(elapsed)"
