#!/bin/sh
# make_test_demo.sh TOFCLI DIR: the demo project the GUI tests copy (the CTest fixture
# workbench_gui_demo), made afresh into a set of its own beside DIR (DIR.run-XXXXXX/demo) and
# published as the link DIR.current once whole, so that a test run beside this one (another ctest
# on the same tree) never copies a half-made demo.
#
# Old sets are removed, but never one in use. Each set has a lock file, DIR.run-XXXXXX/lock:
# - this script holds it shared while it makes the set;
# - a test holds it shared while it copies the set (copyTestDemo, tests/app/gui_test_support.h:
#   it resolves DIR.current once, locks that set's lock file, and checks the file is still there,
#   i.e. the set was not removed before it got the lock);
# - the cleaner below removes a set only under the exclusive lock, taken without waiting: a set
#   someone holds is skipped (the next run removes it). The two newest sets and the one
#   DIR.current names are kept in any case.
# TOF_DEMO_KEEP (default 2) is how many of the newest sets are kept.
set -eu
cli="$1"
dir="$2"
keep=${TOF_DEMO_KEEP:-2}
mkdir -p "$(dirname "$dir")"
new=$(mktemp -d "$dir.run-XXXXXX")
: > "$new/lock"
flock -s "$new/lock" "$cli" demo -q -d "$new/demo"
ln -sfn "$(basename "$new")/demo" "$dir.current.new"
mv -T "$dir.current.new" "$dir.current"

current=$(readlink "$dir.current")
current=${current%/demo}
# shellcheck disable=SC2012  # names made by mktemp: no spaces or newlines
ls -dt "$dir".run-* | tail -n +$((keep + 1)) | while read -r set; do
  [ "$(basename "$set")" = "$current" ] && continue
  if [ -f "$set/lock" ]; then
    # removed under the exclusive lock: a reader that opened the lock file before finds it gone
    flock -x -n "$set/lock" rm -rf "$set" || echo "make_test_demo.sh: $set is in use, kept"
  else
    rm -rf "$set"  # a set made before sets had lock files (or one whose maker was killed early)
  fi
done
