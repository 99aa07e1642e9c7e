#!/usr/bin/env bash
# tofcli objects describe | train | crossval | predict as a user meets them, on a small synthetic
# object-views recording made here (14 views: 7 classes x 2 instances; no data files): what each
# writes and prints, and a clear refusal (exit 1, the culprit named, nothing written) for bad input.
# Usage: tofcli_objects_test.sh path/to/tofcli
set -u
CLI="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
. "$(dirname "$0")/tofcli_checks.sh"  # check NAME COMMANDS; --list, --record DIR, --result DIR NAME

for sub in describe train crossval predict; do
  check "tofcli objects $sub --help names the segmentation options" '"$CLI" objects $sub --help > "$T/h.txt" && grep -q -- "--band-min" "$T/h.txt" && grep -q -- "--plane" "$T/h.txt"'
done
check "crossval --help offers folds by frame range" '"$CLI" objects crossval --help | grep -q "frame-range"'

"$CLI" synth --kind object-views --frames 14 -o "$T/views" -q > /dev/null || { echo "FAIL: synth object-views"; exit 1; }

# describe
check "describe writes one CSV row per view with the descriptor columns, instance, view, fold and class" \
  '"$CLI" objects describe "$T/views" --descriptors hod,sd --csv "$T/d.csv" --arff "$T/d.arff" -q > "$T/out.txt" &&
   grep -q "14 objects, 14 instances, 7 classes" "$T/out.txt" && [ "$(wc -l < "$T/d.csv")" -eq 15 ] &&
   head -1 "$T/d.csv" | grep -q "^hod_0,.*,sd_39,instance,view,fold,class$" && grep -q "@attribute class {" "$T/d.arff"'
check "describe by frame range puts frames 0-6 and 7-13 in two folds" \
  '"$CLI" objects describe "$T/views" --descriptors hod --csv "$T/f.csv" --folds 2 --folds-by frame-range -q > /dev/null &&
   awk -F, "NR>1 { split(\$(NF-2), v, \" \"); if ((v[2] < 7) != (\$(NF-1) == 0)) bad = 1 } END { exit bad }" "$T/f.csv"'
"$CLI" objects describe "$T/no-such-views" --csv "$T/missing.csv" -q 2> "$T/err.txt"; rc=$?
check "describe names a missing folder and writes nothing" '[ $rc -eq 1 ] && grep -q "no-such-views" "$T/err.txt" && [ ! -e "$T/missing.csv" ]'

# train, then predict with the model
check "train writes a k-NN model and says what it learnt" \
  '"$CLI" objects train "$T/views" --descriptors hod,sd -o "$T/knn.json" -q > "$T/out.txt" &&
   grep -q "knn on 14 objects, 14 instances, 7 classes" "$T/out.txt" && grep -q "lambda" "$T/out.txt" &&
   grep -q "tofworkbench.object-classifier" "$T/knn.json"'
"$CLI" objects train "$T/views" --descriptors hod,colour -o "$T/bad.json" -q 2> "$T/err.txt"; rc=$?
check "train names an unknown descriptor kind and writes no model" '[ $rc -eq 1 ] && grep -q "colour" "$T/err.txt" && [ ! -e "$T/bad.json" ]'
check "predict --views on the training views reports the accuracy" \
  '"$CLI" objects predict "$T/knn.json" "$T/views" --views --json "$T/p.json" -q | grep -E -q "^[0-9]+ of 14 views correct" &&
   grep -q "\"accuracy\"" "$T/p.json" && grep -q "\"features_used\"" "$T/p.json"'
check "predict segments a recording with the segmentation options given" \
  '"$CLI" objects predict "$T/knn.json" "$T/views" --min-points 20 --plane rht --json "$T/pr.json" -q | grep -q "14 frame(s)" &&
   grep -q "\"box\"" "$T/pr.json"'
"$CLI" objects predict "$T/knn.json" "$T/views" --band-min 0.3 --band-max 0.1 --json "$T/bad.json" -q 2> "$T/err.txt"; rc=$?
check "predict names a bad height band before any work" '[ $rc -eq 1 ] && grep -q "bandMax" "$T/err.txt" && [ ! -e "$T/bad.json" ]'

# describe --codebook-from: the table's dense SIFT columns on a model's codebook (trained on other views, seed 2)
"$CLI" synth --kind object-views --frames 14 -s 2 -o "$T/other" -q > /dev/null || { echo "FAIL: synth object-views -s 2"; exit 1; }
"$CLI" objects train "$T/other" --descriptors hod,dsift -o "$T/other.json" -q > /dev/null || { echo "FAIL: train on the other views"; exit 1; }
dsift_rows() { python3 -c 'import csv, sys; r = list(csv.reader(open(sys.argv[1]))); c = [i for i, n in enumerate(r[0]) if n.startswith("dsift_")]; print(len(c)); [print(",".join(row[i] for i in c)) for row in r[1:]]' "$1"; }
check "describe --codebook-from MODEL: dsift columns are the model's own on its training views, other than a codebook of the views' own" \
  '"$CLI" objects describe "$T/other" --descriptors dsift --codebook-from "$T/other.json" --csv "$T/cb-other.csv" -q > "$T/out.txt" &&
   grep -q "codebook of .*other.json (500 words)" "$T/out.txt" &&
   python3 -c "import csv, json, sys
m = json.load(open(sys.argv[1]))[\"content\"]; k = m[\"descriptors\"][\"kinds\"].index(\"dsift\")
db = {e[\"view\"]: e[\"parts\"][k] for e in m[\"classifier\"][\"database\"]}
r = list(csv.reader(open(sys.argv[2]))); v = r[0].index(\"view\")
bad = [row[v] for row in r[1:] if max(abs(float(a) - b) for a, b in zip(row[:500], db[row[v]])) > 1e-6]
sys.exit(1 if bad or len(r) != 15 else 0)" "$T/other.json" "$T/cb-other.csv" &&
   "$CLI" objects describe "$T/views" --descriptors dsift --codebook-from "$T/other.json" --csv "$T/cb-views.csv" -q > /dev/null &&
   "$CLI" objects describe "$T/views" --descriptors dsift --csv "$T/own-views.csv" -q > /dev/null &&
   [ "$(dsift_rows "$T/cb-views.csv" | head -1)" = 500 ] && [ "$(dsift_rows "$T/cb-views.csv")" != "$(dsift_rows "$T/own-views.csv")" ]'
"$CLI" objects describe "$T/views" --descriptors hod,sd,hs --codebook-from "$T/other.json" --csv "$T/mismatch.csv" -q > "$T/out.txt" 2> "$T/err.txt"; rc=$?
check "describe refuses a model whose kinds do not cover the asked ones, naming both, before any work" \
  '[ $rc -eq 1 ] && grep -q "descriptors asked (hod,sd,hs) do not match the model.s (hod,dsift)" "$T/err.txt" && [ ! -e "$T/mismatch.csv" ] &&
   ! grep -q "labelled view" "$T/err.txt"'
"$CLI" objects crossval "$T/views" --sets "3D=hod,sd" --folds 2 --descriptors-csv "$T/mismatch.csv" --codebook-from "$T/other.json" -q 2> "$T/err.txt"; rc=$?
check "crossval --descriptors-csv --codebook-from refuses the same mismatch" \
  '[ $rc -eq 1 ] && grep -q "(hod,sd) do not match the model.s (hod,dsift)" "$T/err.txt" && [ ! -e "$T/mismatch.csv" ]'
SCRIPT="$(dirname "$0")/../../scripts/compare-object-classifiers.py"
if /usr/bin/python3 -c "import sklearn" 2> /dev/null; then
  check "compare-object-classifiers.py --test learns on one table and tests on another described with the same model" \
    '/usr/bin/python3 "$SCRIPT" "$T/cb-other.csv" --test "$T/cb-views.csv" --sets "D=dsift;HOD=hod" > "$T/sk.txt" &&
     grep -E -q "^D +[0-9.]+ +[0-9.]+ +[0-9.]+ +dsift$" "$T/sk.txt" && ! grep -q "^HOD" "$T/sk.txt" && grep -q "T1 = .*cb-views.csv: 14 objects" "$T/sk.txt"'
  /usr/bin/python3 "$SCRIPT" "$T/cb-other.csv" --test "$T/d.csv" > /dev/null 2> "$T/err.txt"; rc=$?
  check "compare-object-classifiers.py --test refuses a table with other columns" '[ $rc -ne 0 ] && grep -q "d.csv: its descriptor columns are not those of" "$T/err.txt"'
else
  echo "skipped: compare-object-classifiers.py (no scikit-learn for /usr/bin/python3)"
fi

# crossval
check "crossval prints the table by frame range, a codebook per fold, and writes JSON and CSV" \
  '"$CLI" objects crossval "$T/views" --sets "3D=hod,sd;2D=hs,dsift" --folds 2 --folds-by frame-range --frame-gap 1 \
     --json "$T/cv.json" --csv "$T/cv.csv" -q > "$T/out.txt" &&
   grep -E -q "^3D +[0-9.]+ +[0-9.]+ +hod,sd$" "$T/out.txt" && grep -E -q "^2D +[0-9.]+ +[0-9.]+ +hs,dsift$" "$T/out.txt" &&
   grep -q "2 contiguous frame blocks" "$T/out.txt" && grep -q "codebook per fold from its training views only" "$T/out.txt" &&
   grep -q "within 1 frame" "$T/out.txt" && [ "$(wc -l < "$T/cv.csv")" -eq 5 ] && grep -q "\"fold_of_object\"" "$T/cv.json"'
check "crossval --json holds each cell's confusion matrix (a row per true class, summing with the undecided to its views) and recalls" \
  '/usr/bin/python3 -c "
import json, sys
j = json.load(open(sys.argv[1])); n = len(j[\"classes\"])
for c in j[\"cells\"]:
    m = c[\"confusion\"]
    assert len(m) == n and all(len(r) == n for r in m), c[\"set\"]
    assert sum(map(sum, m)) + c[\"undecided\"] == c[\"total\"] == 14, c[\"set\"]
    assert sum(m[i][i] for i in range(n)) == c[\"correct\"], c[\"set\"]
    assert [p[\"class\"] for p in c[\"per_class\"]] == j[\"classes\"]
    assert (len(c[\"mean_reliability\"]) > 0) == (c[\"classifier\"] == \"knn\"), c[\"classifier\"]
" "$T/cv.json"'
"$CLI" objects crossval "$T/views" --sets "3D=hod,depth" --json "$T/bad.json" -q 2> "$T/err.txt"; rc=$?
check "crossval names a descriptor set with an unknown kind and writes nothing" '[ $rc -eq 1 ] && grep -q "depth" "$T/err.txt" && [ ! -e "$T/bad.json" ]'
"$CLI" objects crossval "$T/views" --objects truth --folds-by frame-range --sets "3D=hod,sd" "$T/gone" -q 2> "$T/err.txt"; rc=$?
check "crossval names a missing input folder" '[ $rc -eq 1 ] && grep -q "gone" "$T/err.txt"'

# track: the k-NN model above on a synthetic object-track recording (3 objects, the last leaving the view)
"$CLI" synth --kind object-track --track-objects 3 --track-leaving --frames 30 -o "$T/track" -q > /dev/null || { echo "FAIL: synth object-track"; exit 1; }
check "track --help names the segmentation options and the CSV columns" \
  '"$CLI" objects track --help > "$T/h.txt" && grep -q -- "--band-min" "$T/h.txt" && grep -q "centroid_x" "$T/h.txt"'
check "track writes the CSV (header, one row per live track and frame, as the JSON lists them) and a summary line" \
  '"$CLI" objects track "$T/knn.json" "$T/track" --csv "$T/tracks.csv" --json "$T/tracks.json" -q > "$T/out.txt" &&
   head -1 "$T/tracks.csv" | grep -q "^frame,time,id,class,confidence,box_x,box_y,box_w,box_h,centroid_x,centroid_y,centroid_z,axis0_x,axis0_y,axis0_z,axis1_x,axis1_y,axis1_z,axis2_x,axis2_y,axis2_z,state,points,quality$" &&
   python3 -c "import json, sys; j = json.load(open(sys.argv[1])); print(sum(len(f[\"tracks\"]) for f in j[\"frames\"]))" "$T/tracks.json" > "$T/n.txt" &&
   [ "$(($(wc -l < "$T/tracks.csv") - 1))" -eq "$(cat "$T/n.txt")" ] && [ "$(cat "$T/n.txt")" -ge 60 ] &&
   grep -E -q "^3 track\(s\) over 30 frame\(s\): [0-9]+ lost, [0-9]+ re-detection\(s\)" "$T/out.txt" &&
   awk -F, "NR > 1 && \$22 != \"tracked\" && \$22 != \"redetected\" && \$22 != \"lost\" { bad = 1 } END { exit bad }" "$T/tracks.csv"'
check "track without a model (none) leaves the class empty" \
  '"$CLI" objects track none "$T/track" --csv "$T/none.csv" -q > /dev/null && awk -F, "NR == 2 { exit (\$4 != \"\") }" "$T/none.csv"'
"$CLI" objects track "$T/no-such-model.json" "$T/track" --csv "$T/bad.csv" -q 2> "$T/err.txt"; rc=$?
check "track names a missing model and writes nothing" '[ $rc -eq 1 ] && grep -q "no-such-model.json" "$T/err.txt" && [ ! -e "$T/bad.csv" ]'
"$CLI" objects track "$T/knn.json" "$T/track" -q 2> "$T/err.txt"; rc=$?
check "track asks for --csv or --json" '[ $rc -eq 1 ] && grep -q -- "--csv" "$T/err.txt"'

exit $fail
