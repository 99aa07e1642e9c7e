#!/usr/bin/env bash
# tofcli as a user meets it: help on every subcommand, reproducible synth output, and clear
# errors with non-zero exit codes. Usage: tofcli_test.sh path/to/tofcli
set -u
CLI="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
. "$(dirname "$0")/tofcli_checks.sh"  # check NAME COMMANDS; --list, --record DIR, --result DIR NAME

check "tofcli --help" '"$CLI" --help > "$T/help.txt" && grep -q "synth" "$T/help.txt"'
for sub in synth import export labels project "project new" "project add" "project remove" "project relocate" "project list" apply-rig info validate render demo calibrate depth-check forest-bench train predict evaluate features; do
  check "tofcli $sub --help" '"$CLI" $sub --help > "$T/h.txt" && grep -qi "usage" "$T/h.txt" && grep -q -- "--help" "$T/h.txt"'
done

check "synth writes a recording" '"$CLI" synth -o "$T/a" -n 3 -s 5 -q > /dev/null'
check "same seed, same bytes" '"$CLI" synth -o "$T/b" -n 3 -s 5 -q > /dev/null && diff -r "$T/a" "$T/b"'
check "other seed, other bytes" '"$CLI" synth -o "$T/c" -n 3 -s 6 -q > /dev/null && ! diff -rq "$T/a" "$T/c" > /dev/null'
check "validate a good recording" '"$CLI" validate -q "$T/a" | grep -q "3 of 3 frames readable"'
check "info names the rig" '"$CLI" info "$T/a" | grep -q "176x144"'
check "render a depth picture" '"$CLI" render "$T/a" -f 2 --stream depth -o "$T/d.png" > /dev/null && test -s "$T/d.png"'

# Projects a user makes: new (preset or named classes), add, list, remove; refusals write nothing.
check "project new with named classes" '"$CLI" project new "$T/proj" --classes background,cup,lid | grep -q "3 classes" && grep -q "\"lid\"" "$T/proj/project.json"'
"$CLI" project new "$T/proj" --preset seed 2> "$T/err.txt"; rc=$?
check "project new refuses a folder that holds a project" '[ $rc -eq 1 ] && grep -q "already holds a project" "$T/err.txt" && grep -q lid "$T/proj/project.json"'
"$CLI" project new "$T/proj2" --preset kinect 2> "$T/err.txt"; rc=$?
check "project new with an unknown preset lists the presets" '[ $rc -eq 1 ] && grep -q "seed, empty" "$T/err.txt" && [ ! -e "$T/proj2" ]'
check "project add two recordings, unique ids" '"$CLI" project add "$T/proj" "$T/a" "$T/b" > "$T/add.txt" && grep -q "  a: " "$T/add.txt" && grep -q "  b: " "$T/add.txt"'
"$CLI" project add "$T/proj" "$T/c" "$T/empty-none" 2> "$T/err.txt"; rc=$?
check "project add with a broken recording adds none" '[ $rc -eq 1 ] && grep -q "empty-none" "$T/err.txt" && ! grep -q "\"c\"" "$T/proj/project.json"'
cp "$T/proj/project.json" "$T/proj.before"
"$CLI" project add "$T/proj" "$T/c" "$T/a" 2> "$T/err.txt"; rc=$?
check "project add with one already there adds none" '[ $rc -eq 1 ] && grep -q "already in the project" "$T/err.txt" && cmp -s "$T/proj/project.json" "$T/proj.before"'
check "project list shows frames and size" '"$CLI" project list "$T/proj" | grep -E -q "^  a +3 frames  176x144"'
check "project remove keeps the project readable" '"$CLI" project remove "$T/proj" b | grep -q "labels stay" && ! "$CLI" project list "$T/proj" | grep -q "^  b "'
mv "$T/a" "$T/a-moved"
check "project list reports a recording that moved" '"$CLI" project list "$T/proj" | grep -q "MISSING"'
check "project relocate finds it again" '"$CLI" project relocate "$T/proj" a "$T/a-moved" > /dev/null && "$CLI" project list "$T/proj" | grep -E -q "^  a +3 frames"'
mv "$T/a-moved" "$T/a"
check "demo project, then info on it" '"$CLI" demo -q -d "$T/demo" > /dev/null && "$CLI" info "$T/demo" | grep -q "\[calibration\]"'
# Painted labels out of a project: one frame painted (a 16-bit label PNG as the workbench saves
# it, class 2 in a 20 x 10 block), exported as an indexed PNG with classes.json.
mkdir -p "$T/demo/labels/tabletop"
python3 "$(dirname "$0")/write_label_png.py" "$T/demo/labels/tabletop/000003.png"
check "labels exports the painted frames as indexed PNGs with classes.json" '"$CLI" labels "$T/demo" --recording tabletop -q -o "$T/lab" | grep -q "1 painted frame" && file "$T/lab/labels/000003.png" | grep -q "colormap" && grep -q cup "$T/lab/classes.json"'
"$CLI" labels "$T/demo" -q -o "$T/lab2" 2> "$T/err.txt"; rc=$?
check "labels asks which recording when the project has several" '[ $rc -eq 1 ] && grep -q "tabletop, calibration" "$T/err.txt" && [ ! -e "$T/lab2" ]'
"$CLI" labels "$T/demo" --recording tabletop -q -o "$T/lab" 2> "$T/err.txt"; rc=$?
check "labels does not overwrite silently" '[ $rc -eq 1 ] && grep -q -i "exists" "$T/err.txt"'
# import: an image-sequence folder made from a synthetic recording (float TIFF depth in metres).
mkdir -p "$T/seq"
cp -r "$T/a/depth" "$T/a/colour0" "$T/seq/"
check "import --dry-run writes nothing" '"$CLI" import "$T/seq" --colour "colour0/*.png" --fx-fy-cx-cy 220,220,87.5,71.5 --dry-run > "$T/plan.txt" && grep -q "frames:      3" "$T/plan.txt" && [ ! -e "$T/imported" ]'
check "import writes a recording info can read" '"$CLI" import "$T/seq" --colour "colour0/*.png" --fx-fy-cx-cy 220,220,87.5,71.5 -o "$T/imported" -q > /dev/null && "$CLI" info "$T/imported" | grep -q "frames     3"'
check "import into a new project's recordings folder, then add it" '"$CLI" project new "$T/iproj" > /dev/null && "$CLI" import "$T/seq" --colour "colour0/*.png" --fx-fy-cx-cy 220,220,87.5,71.5 -o "$T/iproj/recordings/seq" -q > /dev/null && "$CLI" project add "$T/iproj" "$T/iproj/recordings/seq" > /dev/null && "$CLI" project list "$T/iproj" | grep -E -q "^  seq +3 frames"'
mkdir -p "$T/empty"; echo hi > "$T/empty/readme.txt"
"$CLI" import "$T/empty" -o "$T/nothing" 2> "$T/err.txt"; rc=$?
check "import of an unrecognisable folder: exit 1, names it" '[ $rc -eq 1 ] && grep -q "no recognisable recording" "$T/err.txt" && grep -q "$T/empty" "$T/err.txt" && [ ! -e "$T/nothing" ]'
"$CLI" import "$T/seq" --format kinect9 2> "$T/err.txt"; rc=$?
check "import with an unknown format lists the known ones" '[ $rc -eq 1 ] && grep -q "known: auto, tum" "$T/err.txt"'
check "export a frame as PLY with ground-truth labels" '"$CLI" export "$T/a" -f 1 --cloud "$T/f1.ply" | grep -q "ground-truth labels" && head -c 400 "$T/f1.ply" | grep -q "property ushort label"'
mkdir -p "$T/pcd"
check "export an organized PCD, import it back: 176x144" '"$CLI" export "$T/a" -f 1 --cloud "$T/pcd/f1.pcd" > /dev/null && "$CLI" import "$T/pcd" --dry-run | grep -q "depth:       176x144"'
check "export a frame's images" '"$CLI" export "$T/a" -f 2 --images "$T/img" > /dev/null && test -s "$T/img/000002_depth_mm.png" && test -s "$T/img/000002_labels.png"'
check "export frames as a new recording" '"$CLI" export "$T/a" --recording "$T/sub" --frames 0,2 -q > /dev/null && "$CLI" info "$T/sub" | grep -q "frames     2"'
"$CLI" export "$T/a" --cloud "$T/f.xyz" 2> "$T/err.txt"; rc=$?
check "export to an unknown cloud format: exit 1, says so" '[ $rc -eq 1 ] && grep -q ".ply or .pcd" "$T/err.txt" && [ ! -e "$T/f.xyz" ]'
cp "$T/a/calibration.json" "$T/rig-copy.json"
check "apply-rig keeps the previous calibration" '"$CLI" apply-rig "$T/rig-copy.json" "$T/sub" > /dev/null && test -s "$T/sub/calibration.previous.json"'
"$CLI" apply-rig "$T/rig-copy.json" "$T/imported" 2> "$T/err.txt"; rc=$?
check "apply-rig refuses another rig's recording" '[ $rc -eq 1 ] && grep -q "colour cameras" "$T/err.txt" && [ ! -e "$T/imported/calibration.previous.json" ]'
DATA="$(dirname "$0")/../../../shared/data"
if [ -d "$DATA/azure_kinect_pyk4a" ]; then  # the real Azure Kinect frame, when the data is here
  check "import azure-kinect (shared data)" '"$CLI" import "$DATA/azure_kinect_pyk4a" --dry-run | grep -q "fx 504.61  fy 504.73  cx 332.78  cy 348.83"'
fi

"$CLI" > /dev/null 2>&1; rc=$?
check "no subcommand: usage error, exit 2" '[ $rc -eq 2 ]'

"$CLI" info "$T/missing" 2> "$T/err.txt"; rc=$?
check "missing recording: exit 1" '[ $rc -eq 1 ]'
check "missing recording: names it" 'grep -q "$T/missing" "$T/err.txt" && grep -q "not found" "$T/err.txt"'

"$CLI" synth -o "$T/a" -n 1 -q 2> "$T/err.txt"; rc=$?
check "no silent overwrite" '[ $rc -eq 1 ] && grep -q "already exists" "$T/err.txt"'

"$CLI" synth -o "$T/x" --board 8by6 -k checkerboard -q 2> "$T/err.txt"; rc=$?
check "bad --board is explained" '[ $rc -ne 0 ] && grep -q -- "--board" "$T/err.txt" && [ ! -e "$T/x" ]'

"$CLI" synth -o "$T/x" -k tabletop-objects --lighting 4 -q 2> "$T/err.txt"; rc=$?
check "bad --lighting is explained" '[ $rc -eq 1 ] && grep -q -- "--lighting '"'"'4'"'"' is not 1 (daylight), 2 (dim) or 3 (night)" "$T/err.txt" && [ ! -e "$T/x" ]'
"$CLI" synth -o "$T/tt" -k tabletop-objects -n 1 --lighting dim -q > /dev/null
check "tabletop-objects writes instance truth" '[ -f "$T/tt/instances.json" ] && [ -f "$T/tt/instances/000000.png" ] && grep -q "lighting 2" "$T/tt/recording.json"'

"$CLI" synth -k checkerboard -n 3 -o "$T/boards" -q > /dev/null
echo keep > "$T/rig.json"
"$CLI" calibrate "$T/boards" -o "$T/rig.json" -q > /dev/null 2> "$T/err.txt"; rc=$?
check "calibrate with too few views: exit 1, says why" '[ $rc -eq 1 ] && grep -q "found in" "$T/err.txt"'
check "calibrate failure keeps the old rig file" '[ "$(cat "$T/rig.json")" = keep ]'
check "depth-check on the true rig prints offsets" '"$CLI" synth -k checkerboard -n 4 -o "$T/b4" -q > /dev/null && "$CLI" depth-check "$T/b4" -q --heatmap "$T/heat.png" -o "$T/rig-corrected.json" | grep -q "RMS" && test -s "$T/heat.png" && grep -q tof_depth_correction "$T/rig-corrected.json"'
check "forest-bench runs and writes .npy" '"$CLI" forest-bench --rows 2000 --test-rows 500 --cols 12 --repeats 1 --out "$T/fb" | grep -q "held-out accuracy" && test -s "$T/fb/train_x.npy"'
check "calibrate needs a recording or --images" '! "$CLI" calibrate -o "$T/x.json" 2> /dev/null'
# --images of two cameras (left*, right*) are a stereo pair, written as a rig; the check on -o comes
# before any image is read.
touch "$T/left1.png" "$T/right1.png"
"$CLI" calibrate --images "$T/left1.png" "$T/right1.png" -o "$T/pair.yml" 2> "$T/err.txt"; rc=$?
check "calibrate --images of a stereo pair asks for a rig JSON" '[ $rc -eq 1 ] && grep -q "stereo pair (left, right)" "$T/err.txt" && [ ! -e "$T/pair.yml" ]'
if [ -d "$DATA/opencv_stereo_chessboard_9x6" ]; then  # OpenCV's 13 sample pairs, when the data is here
  check "calibrate --images of a stereo pair (shared data): both cameras and the 84 mm baseline" '"$CLI" calibrate --images "$DATA"/opencv_stereo_chessboard_9x6/*.jpg --square 25 -q -o "$T/pair.json" | grep -E -q "^right +centre in ToF frame \(8[2-5]\.[0-9]," && grep -q "\"right\"" "$T/pair.json"'
fi

# The per-pixel forest from the command line (synthetic object-mix frames with ground truth).
"$CLI" synth -k object-mix -n 6 -s 9 -o "$T/mix" -q > /dev/null
check "train writes a model and reports held-out accuracy" '"$CLI" train "$T/mix" --frames 0-3 --holdout-every 4 --pool 200 --candidates 100 --trees 3 -q -o "$T/m.tofforest" --card "$T/card.md" > "$T/train.txt" && grep -q "held out (1 frames)" "$T/train.txt" && grep -q "w/o background" "$T/train.txt" && test -s "$T/m.tofforest"'
check "the model card names classes, digest and the confusion matrix" 'grep -q "| background |" "$T/card.md" && grep -q "data digest" "$T/card.md" && grep -q "Confusion" "$T/card.md"'
check "predict writes indexed label PNGs, posteriors and entropy" '"$CLI" predict "$T/m.tofforest" "$T/mix" --frames 4-5 -q -o "$T/pred" > /dev/null && file "$T/pred/labels/000005.png" | grep -q "colormap" && head -c 80 "$T/pred/posteriors/000004.npy" | grep -q "(144, 176, " && test -s "$T/pred/entropy/000004.npy" && grep -q background "$T/pred/classes.json"'
"$CLI" predict "$T/m.tofforest" "$T/mix" --frames 4 -q -o "$T/pred" > /dev/null 2> "$T/err.txt"; rc=$?
check "predict does not overwrite silently" '[ $rc -eq 1 ] && grep -q -- "--overwrite" "$T/err.txt"'
check "evaluate prints the accuracy table and writes JSON and CSV" '"$CLI" evaluate "$T/m.tofforest" "$T/mix" --frames 4-5 -q --json "$T/ev.json" --csv "$T/ev.csv" | grep -q "confusion" && grep -q globalAccuracyNoBackground "$T/ev.json" && head -1 "$T/ev.csv" | grep -q "truth"'
check "features dumps a matrix with its labels" '"$CLI" features "$T/mix" --frames 0 --pool 30 -q -o "$T/feat" | grep -q "x 30 node functions" && head -c 80 "$T/feat/features.npy" | grep -q ", 30)" && test -s "$T/feat/labels.npy" && grep -q columns "$T/feat/columns.json"'
# An explicit class list: the model has exactly those, in that order; a listed class with no
# labelled pixel in the training frames (frames 0-1 of this seed show no apple) or an unknown
# name is refused before training, naming it.
check "train --classes keeps those classes in that order" '"$CLI" train "$T/mix" --frames 0-1 --pool 100 --candidates 50 --trees 2 -q --classes "stapler,background,bin" -o "$T/c.tofforest" > /dev/null && "$CLI" predict "$T/c.tofforest" "$T/mix" --frames 0 -q -o "$T/cpred" > /dev/null && python3 -c "import json,sys; c=json.load(open(sys.argv[1]))[\"posteriorChannels\"]; sys.exit([x[\"name\"] for x in c] != [\"stapler\", \"background\", \"bin\"])" "$T/cpred/classes.json"'
"$CLI" train "$T/mix" --frames 0-1 --pool 100 --candidates 50 --trees 2 -q --classes "background,apple" -o "$T/bad.tofforest" 2> "$T/err.txt"; rc=$?
check "train --classes refuses a class with no examples, writes nothing" '[ $rc -eq 1 ] && grep -q "class .apple. has no labelled pixel" "$T/err.txt" && [ ! -e "$T/bad.tofforest" ]'
"$CLI" train "$T/mix" --frames 0-1 -q --classes "background,teapot" -o "$T/bad.tofforest" 2> "$T/err.txt"; rc=$?
check "train --classes names an unknown class and lists the known ones" '[ $rc -eq 1 ] && grep -q "no class .teapot.; the labelled data has: background, cup" "$T/err.txt"'
"$CLI" train "$T/mix" --depth 0 -q -o "$T/bad.tofforest" 2> "$T/err.txt"; rc=$?
check "train refuses depth 0 before any work, writes nothing" '[ $rc -eq 1 ] && grep -q "depth" "$T/err.txt" && [ ! -e "$T/bad.tofforest" ]'
"$CLI" train "$T/mix" --fraction 1.5 -q -o "$T/bad.tofforest" 2> "$T/err.txt"; rc=$?
check "train refuses a fraction over 1" '[ $rc -eq 1 ] && grep -q "fraction" "$T/err.txt" && [ ! -e "$T/bad.tofforest" ]'
"$CLI" train "$T/mix" -q -o "$T/no/such/dir/m.tofforest" 2> "$T/err.txt"; rc=$?
check "train checks the output folder first" '[ $rc -eq 1 ] && grep -q "does not exist" "$T/err.txt"'
head -c 3000 "$T/m.tofforest" > "$T/cut.tofforest"
"$CLI" predict "$T/cut.tofforest" "$T/mix" -q -o "$T/p2" 2> "$T/err.txt"; rc=$?
check "a truncated model is refused by name" '[ $rc -eq 1 ] && grep -q "cut.tofforest" "$T/err.txt" && [ ! -e "$T/p2" ]'
echo '{"forest": {"trees": "five"}}' > "$T/settings.json"
"$CLI" train "$T/mix" --settings "$T/settings.json" -q -o "$T/bad.tofforest" 2> "$T/err.txt"; rc=$?
check "a bad settings file names the field" '[ $rc -eq 1 ] && grep -q "trees" "$T/err.txt" && grep -q "settings.json" "$T/err.txt"'

check "objects segment writes every frame's objects and masks" '"$CLI" objects segment "$T/mix" --json "$T/objects.json" --masks "$T/objmasks" -q > "$T/seg.txt" && grep -q "object(s)" "$T/seg.txt" && grep -q "\"box\"" "$T/objects.json" && file "$T/objmasks/000000.png" | grep -q "colormap"'
"$CLI" objects segment "$T/mix" --json "$T/bad.json" --band-min 0.3 --band-max 0.1 -q 2> "$T/err.txt"; rc=$?
check "objects segment names a bad band and writes nothing" '[ $rc -eq 1 ] && grep -q "bandMax" "$T/err.txt" && [ ! -e "$T/bad.json" ]'
"$CLI" objects segment "$T/no-such-recording" --json "$T/bad.json" -q 2> "$T/err.txt"; rc=$?
check "objects segment names a missing recording" '[ $rc -eq 1 ] && grep -q "no-such-recording" "$T/err.txt"'

head -c 100 "$T/a/colour0/000001.png" > "$T/trunc" && mv "$T/trunc" "$T/a/colour0/000001.png"
"$CLI" validate -q "$T/a" > "$T/out.txt"; rc=$?
check "validate finds a truncated image" '[ $rc -ne 0 ] && grep -q "colour0/000001.png" "$T/out.txt" && grep -q "2 of 3" "$T/out.txt"'

exit $fail
