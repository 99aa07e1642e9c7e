#!/bin/sh
# make_test_demo.sh TOFCLI DIR: the demo project the GUI tests copy (the CTest fixture
# workbench_gui_demo), made afresh into a folder of its own beside DIR and published as the link
# DIR.current once whole, so that a test run beside this one (another ctest on the same tree)
# never copies a half-made or deleted demo; the two newest are kept.
set -eu
cli="$1"
dir="$2"
mkdir -p "$(dirname "$dir")"
new=$(mktemp -d "$dir.run-XXXXXX")
"$cli" demo -q -d "$new/demo"
ln -sfn "$(basename "$new")/demo" "$dir.current.new"
mv -T "$dir.current.new" "$dir.current"
ls -dt "$dir".run-* | tail -n +3 | xargs -r rm -rf
