#!/usr/bin/env bash
# Bad input around a whole project (issue 21), through tofcli and tofworkbench as separate
# processes, one part a CTest entry (project_bad_input_<part>):
#   lock      two workbenches on one project: the second is told who has it (program, pid, host)
#             and changes nothing; tofcli's project commands too; a SIGKILLed holder blocks nobody
#   path      a recording and a project on paths with spaces and non-ASCII characters: import,
#             project, train, predict, export, labels and the workbench (also under LC_ALL=C)
#   newer     a project and a recording written by a newer version: refused naming both versions
#   readonly  a read-only project folder: read and opened, refused writes name what, nothing changes
#   cli       mistyped command-line values (a frame past the end, a class the data lacks, ...)
# Usage: project_bad_input_test.sh TOFCLI TOFWORKBENCH PART (the workbench under Xvfb, as CTest runs it)
set -u
CLI="$1"
APP="$2"
PART="$3"
T=$(mktemp -d)
RO_MOUNT=
cleanup() {
  [ -n "$RO_MOUNT" ] && umount -l "$RO_MOUNT" 2> /dev/null
  [ -n "${WB:-}" ] && kill -KILL "$WB" 2> /dev/null
  chmod -R u+w "$T" 2> /dev/null
  rm -rf "$T"
}
trap cleanup EXIT
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }
HOST=$(hostname)

# A project with one synthetic recording in folder $1 (the recording beside it, in "$1 rec").
make_project() {
  "$CLI" synth -k object-mix -n 2 -s 4 -o "$1 rec" -q > /dev/null &&
    "$CLI" project new "$1" --classes background,cup,box > /dev/null &&
    "$CLI" project add "$1" "$1 rec" > /dev/null
}
# Every file under $1 with its checksum (hidden ones too), for "nothing changed".
snapshot() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 md5sum); }

case "$PART" in
lock)
  P="$T/shared project"
  make_project "$P" || { echo "FAIL: cannot make the project"; exit 1; }
  "$CLI" synth -n 2 -s 5 -o "$T/second rec" -q > /dev/null
  "$APP" "$P" > "$T/first.log" 2>&1 &
  WB=$!
  # Open: its lock names it and its label journal is made (the journal comes just after the lock).
  for _ in $(seq 1 600); do grep -q "\"pid\":$WB," "$P/.project.lock" 2> /dev/null && [ -e "$P/.journal/labels.journal" ] && break; sleep 0.1; done
  check "the first workbench holds the lock, named in .project.lock" 'grep -q "\"program\":\"tofworkbench\"" "$P/.project.lock" && grep -q "\"pid\":$WB," "$P/.project.lock" && grep -q "\"host\":\"$HOST\"" "$P/.project.lock"'
  snapshot "$P" > "$T/before.txt"
  "$APP" "$P" --screenshot "$T/second.png" > /dev/null 2> "$T/err.txt"; rc=$?
  cat "$T/err.txt"
  check "a second workbench is refused naming the first (program, pid, host)" '[ $rc -eq 1 ] && grep -q "is open in another program: tofworkbench (pid $WB on host $HOST, since 20" "$T/err.txt" && grep -q "Nothing was changed" "$T/err.txt" && [ ! -e "$T/second.png" ]'
  "$CLI" project add "$P" "$T/second rec" 2> "$T/err.txt"; rc=$?
  cat "$T/err.txt"
  check "tofcli project add is refused naming the workbench" '[ $rc -eq 1 ] && grep -q "$P: the project is open in tofworkbench (pid $WB on host $HOST" "$T/err.txt"'
  "$CLI" project remove "$P" "shared project rec" 2> "$T/err.txt"; rc=$?
  check "tofcli project remove is refused too" '[ $rc -eq 1 ] && grep -q "(pid $WB on host" "$T/err.txt"'
  check "tofcli project list reads it meanwhile" '"$CLI" project list "$P" | grep -q "2 frames"'
  snapshot "$P" > "$T/after.txt"
  check "nothing in the project changed (but the lock file, which names the holder still)" 'diff "$T/before.txt" "$T/after.txt"'
  check "the first workbench is still running" 'kill -0 $WB'
  # Killed as a crash would stop it: its name stays in the lock file, the lock does not.
  kill -KILL "$WB"
  wait "$WB" 2> /dev/null
  check "after a SIGKILL the lock file still names the dead workbench" 'grep -q "\"pid\":$WB," "$P/.project.lock"'
  "$APP" "$P" --screenshot "$T/second.png" > /dev/null 2> "$T/err.txt"; rc=$?
  check "a second workbench opens it after the first was killed" '[ $rc -eq 0 ] && test -s "$T/second.png"'
  check "and let go of it when it quit (the lock file is empty)" '[ ! -s "$P/.project.lock" ]'
  check "tofcli project add works after the kill" '"$CLI" project add "$P" "$T/second rec" | grep -q "second_rec\|second-rec\|second rec"'
  WB=
  ;;
path)
  D="$T/Daten mit Leerzeichen äöü ß 日本語 (2)"
  mkdir -p "$D"
  R="$D/Aufnahme é ñ"
  check "synth into the path" '"$CLI" synth -k object-mix -n 3 -s 7 -o "$R" -q > /dev/null && "$CLI" validate -q "$R" | grep -q "3 of 3 frames readable"'
  mkdir -p "$D/Bilder ø"
  cp -r "$R/depth" "$R/colour0" "$D/Bilder ø/"
  check "import an image folder from the path into the path" '"$CLI" import "$D/Bilder ø" --colour "colour0/*.png" --fx-fy-cx-cy 220,220,87.5,71.5 -o "$D/Import ü" -q > /dev/null && "$CLI" info "$D/Import ü" | grep -q "frames     3"'
  P="$D/Projekt à la carte"
  check "project new and add on the path" '"$CLI" project new "$P" --classes background,cup,box > /dev/null && "$CLI" project add "$P" "$R" "$D/Import ü" > "$T/add.txt" && "$CLI" project list "$P" | grep -E -q "3 frames"'
  check "the project stores the recordings relative, in UTF-8" 'grep -q "Aufnahme é ñ" "$P/project.json"'
  check "the ids spell the marked letters in ASCII (Aufnahme_e_n, Import_u)" '"$CLI" project list "$P" | grep -q "^  Aufnahme_e_n " && "$CLI" project list "$P" | grep -q "^  Import_u "'
  L1="$D/$(printf 'M\xfcnchen')"  # a Latin-1 name, as unpacked from an old archive
  cp -r "$R" "$L1"
  "$CLI" project add "$P" "$L1" > /dev/null 2> "$T/latin1.txt"; rc=$?
  cat "$T/latin1.txt"
  "$CLI" project new "$D/Projekt latin1" --classes "$(printf 'background,B\xfccher')" > /dev/null 2> "$T/latin1-class.txt"; rc2=$?
  check "a class name typed in Latin-1 is refused, naming the byte, and no project is made" '[ $rc2 -ne 0 ] && grep -a -q "is not UTF-8 text (byte 0xFC)" "$T/latin1-class.txt" && [ ! -e "$D/Projekt latin1" ]'
  check "a folder named in Latin-1 is refused, naming the byte, and the project is kept" '[ $rc -ne 0 ] && grep -a -q "its path is not UTF-8 text (byte 0xFC)" "$T/latin1.txt" && [ "$("$CLI" project list "$P" | grep -c " 3 frames")" -eq 2 ]'
  check "a recording in the Latin-1 folder trains and predicts, its name shown in UTF-8" '"$CLI" train "$L1" --frames 0-1 --pool 60 --candidates 30 --trees 2 -q -o "$T/latin1.tofforest" > /dev/null && grep -q "München frames 0-1" "$T/latin1.tofforest" && "$CLI" predict "$T/latin1.tofforest" "$L1" --frames 1 -q -o "$T/latin1-pred" > /dev/null && grep -q "\"recording\": \".*München\"" "$T/latin1-pred/classes.json"'
  L1I="$D/$(printf 'Bilder \xe9t\xe9')"
  cp -r "$D/Bilder ø" "$L1I"
  check "images in a Latin-1 folder import, the recording named in UTF-8" '"$CLI" import "$L1I" --colour "colour0/*.png" --fx-fy-cx-cy 220,220,87.5,71.5 -o "$T/latin1-import" -q > /dev/null && grep -q "\"name\": \"Bilder été\"" "$T/latin1-import/recording.json"'
  check "train on the recording (ground truth) to a model on the path" '"$CLI" train "$R" --frames 0-1 --pool 60 --candidates 30 --trees 2 -q -o "$D/Modell ß.tofforest" > /dev/null && test -s "$D/Modell ß.tofforest"'
  check "predict with it" '"$CLI" predict "$D/Modell ß.tofforest" "$R" --frames 2 -q -o "$D/Vorhersage ä" > /dev/null && [ -n "$(ls -A "$D/Vorhersage ä")" ]'
  check "export a cloud and images to the path" '"$CLI" export "$R" -f 1 --cloud "$D/Wolke ü.ply" > /dev/null && head -c 200 "$D/Wolke ü.ply" | grep -q "^ply" && "$CLI" export "$R" -f 2 --images "$D/Bilder aus ä" > /dev/null && test -s "$D/Bilder aus ä/000002_depth_mm.png"'
  # Painted labels (a 16-bit label PNG as the workbench writes it) exported from the project.
  ID=$("$CLI" project list "$P" | sed -n 's/^  \([^ ]*\) \+3 frames.*Aufnahme.*/\1/p' | head -1)
  [ -z "$ID" ] && ID=$(grep -o '"id": *"[^"]*"' "$P/project.json" | head -1 | sed 's/.*"\([^"]*\)"$/\1/')
  mkdir -p "$P/labels/$ID"
  python3 "$(dirname "$0")/write_label_png.py" "$P/labels/$ID/000001.png"
  check "labels of the project exported to the path" '"$CLI" labels "$P" --recording "$ID" -q -o "$D/Etiketten ö" | grep -q "1 painted frame" && grep -q cup "$D/Etiketten ö/classes.json"'
  "$APP" "$P" --screenshot "$D/Bildschirm ü.png" > /dev/null 2> "$T/err.txt"; rc=$?
  cat "$T/err.txt"
  check "the workbench opens the project on the path and writes a screenshot there" '[ $rc -eq 0 ] && head -c 8 "$D/Bildschirm ü.png" | grep -q PNG'
  LC_ALL=C LANG=C "$APP" "$D/Import ü" --screenshot "$D/Bildschirm C ü.png" > /dev/null 2> "$T/err.txt"; rc=$?
  cat "$T/err.txt"
  check "and a recording on the path under LC_ALL=C" '[ $rc -eq 0 ] && head -c 8 "$D/Bildschirm C ü.png" | grep -q PNG'
  check "tofcli under LC_ALL=C reads the project on the path" 'LC_ALL=C LANG=C "$CLI" project list "$P" | grep -E -q "3 frames"'
  ;;
newer)
  P="$T/newer project"
  make_project "$P" || { echo "FAIL: cannot make the project"; exit 1; }
  rm -f "$P/.project.lock"  # left (empty) by tofcli project add
  sed -i 's/"version": 1/"version": 7/' "$P/project.json"
  cp "$P/project.json" "$T/project.before"
  "$CLI" project list "$P" 2> "$T/err.txt"; rc=$?
  cat "$T/err.txt"
  check "tofcli refuses a newer project naming both versions" '[ $rc -eq 1 ] && grep -q "project.json: written by a newer ToF Workbench (tofworkbench.project version 7; this build reads up to 1)" "$T/err.txt"'
  "$CLI" project add "$P" "$P rec" 2> "$T/err.txt"; rc=$?
  check "tofcli project add refuses it and writes nothing" '[ $rc -eq 1 ] && grep -q "version 7; this build reads up to 1" "$T/err.txt" && cmp -s "$P/project.json" "$T/project.before"'
  "$APP" "$P" --screenshot "$T/never.png" > /dev/null 2> "$T/err.txt"; rc=$?
  cat "$T/err.txt"
  check "the workbench refuses it naming both versions" '[ $rc -eq 1 ] && grep -q "version 7; this build reads up to 1" "$T/err.txt" && [ ! -e "$T/never.png" ] && cmp -s "$P/project.json" "$T/project.before"'
  check "and takes no lock in it" '[ ! -e "$P/.project.lock" ]'
  "$CLI" train "$P rec" --frames 0 --pool 60 --candidates 30 --trees 2 -q -o "$T/m.tofforest" > /dev/null
  sed -i 's/^  "version": 1$/  "version": 4/' "$T/m.tofforest"
  "$CLI" predict "$T/m.tofforest" "$P rec" --frames 1 -q -o "$T/pred" 2> "$T/err.txt"; rc=$?
  cat "$T/err.txt"
  check "a newer model is refused naming both versions" '[ $rc -eq 1 ] && grep -q "m.tofforest: written by a newer ToF Workbench (tofworkbench.pixel-forest version 4; this build reads up to 1)" "$T/err.txt" && [ ! -e "$T/pred" ]'
  sed -i 's/"version": *1/"version": 3/' "$P rec/recording.json"
  "$CLI" info "$P rec" 2> "$T/err.txt"; rc=$?
  cat "$T/err.txt"
  check "a newer recording is refused naming both versions" '[ $rc -eq 1 ] && grep -q "recording.json: written by a newer ToF Workbench (tofworkbench.recording version 3; this build reads up to" "$T/err.txt"'
  ;;
readonly)
  P="$T/read-only project"
  make_project "$P" || { echo "FAIL: cannot make the project"; exit 1; }
  "$CLI" synth -n 2 -s 5 -o "$T/other" -q > /dev/null
  rm -f "$P/.project.lock"  # left (empty) by tofcli project add
  if [ "$(id -u)" -eq 0 ]; then  # root ignores permissions: a read-only bind mount, as a read-only disk
    mount --bind "$P" "$P" 2> /dev/null && RO_MOUNT="$P" && mount -o remount,bind,ro "$P" 2> /dev/null ||
      { echo "skipped: cannot mount $P read-only here"; exit 77; }
  else
    chmod -R a-w "$P"
  fi
  snapshot "$P" > "$T/before.txt"
  check "the folder is read-only" '! touch "$P/x" 2> /dev/null'
  check "tofcli project list reads it" '"$CLI" project list "$P" | grep -E -q "2 frames"'
  "$CLI" project add "$P" "$T/other" 2> "$T/err.txt"; rc=$?
  cat "$T/err.txt"
  check "tofcli project add says what it could not write" '[ $rc -eq 1 ] && grep -q "$P/project.json" "$T/err.txt" && grep -E -q "Read-only file system|Permission denied" "$T/err.txt"'
  "$APP" "$P" --screenshot "$T/ro.png" > /dev/null 2> "$T/err.txt"; rc=$?
  cat "$T/err.txt"
  check "the workbench opens it" '[ $rc -eq 0 ] && test -s "$T/ro.png"'
  snapshot "$P" > "$T/after.txt"
  check "nothing in it changed, no lock file was made" 'diff "$T/before.txt" "$T/after.txt" && [ ! -e "$P/.project.lock" ]'
  ;;
cli)
  # Command-line values a user mistypes: exit 1, the value and what is allowed named, nothing written.
  "$CLI" synth -k object-mix -n 3 -s 3 -o "$T/rec" -q > /dev/null
  "$CLI" render "$T/rec" -f 99 --stream depth -o "$T/x.png" 2> "$T/err.txt"; rc=$?
  check "render of a frame past the end names the range" '[ $rc -eq 1 ] && grep -q "frame 99 is outside the recording.s 0..2" "$T/err.txt" && [ ! -e "$T/x.png" ]'
  "$CLI" train "$T/rec" --classes background,unicorn -q -o "$T/m.tofforest" 2> "$T/err.txt"; rc=$?
  check "train with a class the data lacks lists the classes it has" '[ $rc -eq 1 ] && grep -q "there is no class .unicorn.; the labelled data has: background, cup" "$T/err.txt" && [ ! -e "$T/m.tofforest" ]'
  "$CLI" train "$T/rec" --frames 5-2 -q -o "$T/m.tofforest" 2> "$T/err.txt"; rc=$?
  check "a frame range that runs backwards is named" '[ $rc -eq 1 ] && grep -q -- "--frames: range 5-2 runs backwards" "$T/err.txt" && [ ! -e "$T/m.tofforest" ]'
  mkdir -p "$T/seq" && cp -r "$T/rec/depth" "$T/seq/"
  "$CLI" import "$T/seq" --fx-fy-cx-cy 220,220,87.5 -o "$T/imp" 2> "$T/err.txt"; rc=$?
  check "intrinsics of three numbers are refused before any work" '[ $rc -eq 1 ] && grep -q -- "--fx-fy-cx-cy expects four numbers \"fx,fy,cx,cy\" in pixels, got \"220,220,87.5\"" "$T/err.txt" && [ ! -e "$T/imp" ]'
  echo "a plain file" > "$T/blocker"
  "$CLI" import "$T/seq" --fx-fy-cx-cy 220,220,87.5,71.5 -o "$T/blocker/out" -q > /dev/null 2> "$T/err.txt"; rc=$?
  check "an import target under a plain file says it is a file" '[ $rc -eq 1 ] && grep -q "blocker/out: its folder .*blocker is a file, not a folder" "$T/err.txt"'
  "$CLI" export "$T/rec" -f 0 --cloud "$T/nowhere/f.ply" 2> "$T/err.txt"; rc=$?
  check "an export into a folder that does not exist says so" '[ $rc -eq 1 ] && grep -q "nowhere.* does not exist" "$T/err.txt" && [ ! -e "$T/nowhere" ]'
  "$CLI" synth -o "$T/sz" --tof-size 123x45 -q 2> "$T/err.txt"; rc=$?
  check "an unsupported ToF size lists the sizes" '[ $rc -eq 1 ] && grep -q -- "--tof-size 123x45 is not supported (176x144, 640x480 or 1280x720)" "$T/err.txt" && [ ! -e "$T/sz" ]'
  ;;
*)
  echo "unknown part $PART (lock, path, newer, readonly, cli)" >&2
  exit 2
  ;;
esac
exit $fail
