#!/bin/sh
# make_test_demo_test.sh SCRIPT: the demo fixture's cleaner (tests/app/make_test_demo.sh) removes
# old demo sets but never one in use: one a test holds (its lock file held shared, as
# copyTestDemo holds it while copying), one whose maker is still making it, or the one the link
# names. A stand-in for tofcli writes a numbered project.json, so the test needs no build.
set -eu
script="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# The stand-in: "demo -q -d DIR" makes DIR/project.json; the first one to see $tmp/hold waits
# until that file is removed (a demo being made while another run cleans up).
cat > "$tmp/cli" <<EOF
#!/bin/sh
mkdir -p "\$4"
n=\$(cat "$tmp/count" 2>/dev/null || echo 0); n=\$((n + 1)); echo \$n > "$tmp/count"
echo "{\"demo\": \$n}" > "\$4/project.json"
if [ -e "$tmp/hold" ] && [ ! -e "$tmp/holding" ]; then touch "$tmp/holding"; while [ -e "$tmp/hold" ]; do sleep 0.05; done; fi
EOF
chmod +x "$tmp/cli"
dir="$tmp/build/workbench_gui_demo"

make_demo() { "$script" "$tmp/cli" "$dir"; sleep 0.02; }  # (ls -t orders by mtime: no two sets in one tick)
sets() { ls -d "$dir".run-* 2>/dev/null | wc -l; }
current_demo() { sed 's/[^0-9]//g' "$dir.current/project.json"; }
set_of() { dirname "$(readlink -f "$dir.current")"; }

make_demo
[ "$(current_demo)" = 1 ] || fail "the link does not name the first demo"
first=$(set_of)

# A test copying the first set holds its lock; three more runs do not remove it, they remove the
# unheld old set, and keep the two newest.
exec 9< "$first/lock"
flock -s 9
make_demo; second=$(set_of)
make_demo
out=$(make_demo 2>&1)
echo "$out" | grep -q "in use, kept" || fail "the cleaner did not say it kept the set in use: $out"
[ -f "$first/demo/project.json" ] || fail "a set a test holds was removed"
[ ! -e "$second" ] || fail "an old set no test holds was kept"
[ "$(sets)" = 3 ] || fail "expected the held set and the two newest, found $(sets) sets"
[ "$(current_demo)" = 4 ] || fail "the link does not name the newest demo"

# Released, the next run removes it.
exec 9<&-
make_demo
[ ! -e "$first" ] || fail "the set was kept after its test let it go"
[ "$(sets)" = 2 ] || fail "expected the two newest sets, found $(sets)"

# A set still being made (its maker holds its lock) survives a run that keeps no old sets at all;
# the run keeps the set its link names too, and the maker then publishes a whole demo.
touch "$tmp/hold"
"$script" "$tmp/cli" "$dir" &
maker=$!
while [ ! -e "$tmp/holding" ]; do sleep 0.05; done
TOF_DEMO_KEEP=0 "$script" "$tmp/cli" "$dir" > /dev/null 2>&1
[ "$(sets)" = 2 ] || fail "expected the set being made and the one linked, found $(sets)"
rm "$tmp/hold"
wait "$maker" || fail "the maker of the held set failed"
[ "$(current_demo)" = 6 ] || fail "the set made meanwhile was not published whole (link names demo $(current_demo))"
[ -f "$(set_of)/lock" ] || fail "a published set has no lock file"
echo "demo fixture cleaner: in-use sets kept, old ones removed"
