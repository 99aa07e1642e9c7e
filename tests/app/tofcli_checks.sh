# check NAME COMMANDS for the tofcli_*_test.sh scripts (sourced by them, after T and fail are set),
# and the modes that give every check a CTest entry of its own (tests/CMakeLists.txt):
#   script CLI ...                     runs every check, prints ok/FAIL for each, exit 1 if one failed
#   script CLI ... --list              prints the checks' entry names, one a line, and runs nothing
#                                      (CLI is `true` then, sleeps return at once): cmake reads these
#   script CLI ... --record DIR        runs every check, keeps each one's outcome and output in DIR;
#                                      exit 0 when the script reached its end (the CTest fixture).
#                                      Written into a folder of its own beside DIR and published
#                                      as the link DIR.current when it ends, so that a run beside
#                                      it (another ctest on the same tree) never reads a half-written
#                                      or deleted set; the two newest sets are kept
#   script CLI ... --result DIR NAME   the outcome of check NAME (an entry name) from DIR: its output,
#                                      ok or FAIL, and its exit code (one CTest entry per check)
# An entry name is the check's name with every run of other characters than letters and digits
# made one underscore ("import --dry-run writes nothing" is import_dry_run_writes_nothing).
tof_check_mode=all
tof_check_dir=
tof_check_name=
tof_check_args=("$@")
for ((tof_i = 0; tof_i < ${#tof_check_args[@]}; ++tof_i)); do
  case "${tof_check_args[tof_i]}" in
    --list) tof_check_mode=list ;;
    --record) tof_check_mode=record; tof_check_dir="${tof_check_args[tof_i + 1]:-}" ;;
    --result) tof_check_mode=result; tof_check_dir="${tof_check_args[tof_i + 1]:-}"; tof_check_name="${tof_check_args[tof_i + 2]:-}" ;;
  esac
done
if [ "$tof_check_mode" != all ] && [ "$tof_check_mode" != list ] && [ -z "$tof_check_dir" ]; then
  echo "$0: --$tof_check_mode needs a folder" >&2
  exit 2
fi

tof_check_slug() { printf '%s' "$1" | tr -c 'A-Za-z0-9' '_' | sed -e 's/__*/_/g' -e 's/^_//' -e 's/_$//'; }

case "$tof_check_mode" in
  result)
    if [ -z "$tof_check_name" ]; then echo "$0: --result needs a check name" >&2; exit 2; fi
    [ -d "$tof_check_dir.current" ] && tof_check_dir="$tof_check_dir.current"
    if [ ! -f "$tof_check_dir/$tof_check_name.rc" ]; then
      if [ -f "$tof_check_dir/.complete" ]; then
        echo "FAIL: no check $tof_check_name in $0 (the list cmake read is out of date: configure again)"
      else
        echo "FAIL: $tof_check_name did not run: the script stopped before it (see the output of its _run entry)"
      fi
      exit 1
    fi
    cat "$tof_check_dir/$tof_check_name.out"
    exit "$(cat "$tof_check_dir/$tof_check_name.rc")"
    ;;
  list)
    exec 3>&1 > /dev/null 2>&1
    CLI=true
    sleep() { :; }
    check() { tof_check_slug "$1" >&3; echo >&3; }
    ;;
  record)
    tof_check_link="$tof_check_dir.current"
    mkdir -p "$(dirname "$tof_check_dir")" && tof_check_dir=$(mktemp -d "$tof_check_dir.run-XXXXXX") || exit 1
    # The script's own exit code is its end: `exit $fail` gives 0 here, an early exit its own code.
    # Published either way (an early exit's entries then say that their check did not run).
    tof_check_publish() {
      [ "$1" -eq 0 ] && touch "$tof_check_dir/.complete"
      ln -sfn "$(basename "$tof_check_dir")" "$tof_check_link.new" && mv -T "$tof_check_link.new" "$tof_check_link"
      ls -dt "${tof_check_link%.current}".run-* 2> /dev/null | tail -n +3 | xargs -r rm -rf
    }
    trap 'tof_rc=$?; tof_check_publish $tof_rc; rm -rf "$T"; exit $tof_rc' EXIT
    check() {  # (its variables tof_-named: a check's commands read the script's own, as $rc)
      local tof_slug tof_out tof_rc
      tof_slug=$(tof_check_slug "$1")
      tof_out="$tof_check_dir/$tof_slug.out"
      if [ -e "$tof_check_dir/$tof_slug.rc" ]; then echo "FAIL: two checks are named $tof_slug" | tee -a "$tof_out"; fail=1; return; fi
      eval "$2" > "$tof_out.part" 2>&1
      tof_rc=$?
      cat "$tof_out.part" && mv "$tof_out.part" "$tof_out"
      if [ $tof_rc -ne 0 ]; then echo "FAIL: $1" | tee -a "$tof_out"; echo 1 > "$tof_check_dir/$tof_slug.rc"
      else echo "ok: $1" | tee -a "$tof_out"; echo 0 > "$tof_check_dir/$tof_slug.rc"; fi
    }
    ;;
  all)
    check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }
    ;;
esac
