#!/usr/bin/env bash
# Writes the man pages from the programs' own --help (run by the build, see TofInstall.cmake):
#   tof_man_pages.sh OUT_DIR VERSION TOFCLI TOFWORKBENCH
# OUT_DIR gets tofworkbench.1, tofcli.1 and tofcli-CMD.1 for every command `tofcli --help`
# lists; a command with subcommands of its own (project, objects) carries their help too.
# Nothing here knows the commands: a new one gets its page on the next build.
set -euo pipefail
out="$1" version="$2" tofcli="$3" workbench="$4"
command -v help2man >/dev/null || { echo "tof_man_pages: help2man not found (apt-get install help2man)" >&2; exit 1; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rm -rf "$out.tmp" && mkdir -p "$out.tmp"
source_label="ToF Workbench $version"
manual="ToF Workbench manual"

# help2man runs "PROG --help" and "PROG --version"; a wrapper per page gives each its name.
wrapper() {  # NAME VERSION_NAME COMMAND...
  local name="$1" vname="$2"; shift 2
  {
    echo '#!/bin/bash'
    echo "case \"\$1\" in --version) echo '$vname $version'; exit 0;; esac"
    printf 'exec -a tofcli %s' "$(printf '%q ' "$@")"
    echo ' "$@"'
  } >"$work/$name"
  chmod +x "$work/$name"
}

# The "Subcommands:" list of a CLI11 help text: "  name   description" (two spaces in).
subcommands() { awk '/^Subcommands:/{on=1; next} on && /^$/{exit} on && /^  [a-z]/{print $1}'; }
summary() {  # the first sentence of NAME's line in a Subcommands list, lower-cased first letter
  awk -v n="$1" '/^Subcommands:/{on=1; next} on && $1 == n {sub(/^  [^ ]+ +/, ""); print; exit}' |
    sed -E 's/([.:]) .*$//; s/[.:]$//; s/^(.)/\L\1/'
}
# A help text as a literal man block: backslashes and leading dots escaped.
literal() { sed -e 's/\\/\\e/g' -e 's/^\([.'"'"']\)/\\\&\1/'; }

top_help="$("$tofcli" --help)"
commands=$(subcommands <<<"$top_help")
[ -n "$commands" ] || { echo "tof_man_pages: no commands in '$tofcli --help'" >&2; exit 1; }

see_also="tofcli(1), tofworkbench(1)"
for c in $commands; do see_also+=", tofcli-$c(1)"; done

# The pages' date is the commit's (help2man reads SOURCE_DATE_EPOCH): the same source, the same pages.
if [ -z "${SOURCE_DATE_EPOCH:-}" ]; then
  SOURCE_DATE_EPOCH=$(git -C "$(dirname "$0")" log -1 --format=%ct 2>/dev/null || true)
  [ -n "$SOURCE_DATE_EPOCH" ] && export SOURCE_DATE_EPOCH || unset SOURCE_DATE_EPOCH
fi

command_page() {  # COMMAND
  local c="$1" name="tofcli-$1" inc="$work/tofcli-$1.h2m" help subs s
  wrapper "$name" "$name" "$tofcli" "$c"
  help="$("$tofcli" "$c" --help)"
  subs=$(subcommands <<<"$help")
  if [ -n "$subs" ]; then
    echo "[COMMANDS]" >"$inc"
    for s in $subs; do
      echo ".SS \"tofcli $c $s\""
      echo ".nf"
      "$tofcli" "$c" "$s" --help | literal
      echo ".fi"
    done >>"$inc"
  fi
  printf '[SEE ALSO]\ntofcli(1)\n' >>"$inc"
  help2man -N -s 1 -S "$source_label" -m "$manual" -n "$(summary "$c" <<<"$top_help")" \
    -i "$inc" -o "$out.tmp/$name.1" "$work/$name"
}

# One page per job, as many at a time as there are cores (help2man is a Perl start each);
# each job is waited for once, oldest first, and any failure fails the whole run.
max_jobs=$(nproc 2>/dev/null || echo 2)
pids=() next=0 failed=0
for c in $commands; do
  if [ $((${#pids[@]} - next)) -ge "$max_jobs" ]; then
    wait "${pids[next]}" || failed=1
    next=$((next + 1))
  fi
  command_page "$c" &
  pids+=($!)
done
for ((; next < ${#pids[@]}; next++)); do wait "${pids[next]}" || failed=1; done
[ "$failed" = 0 ] || { echo "tof_man_pages: a command's page failed" >&2; exit 1; }

wrapper tofcli tofcli "$tofcli"
printf '[SEE ALSO]\n%s\n' "$see_also" >"$work/tofcli.h2m"
printf '[COMMANDS]\nEvery command has a page of its own: man tofcli-COMMAND (for example man tofcli-train).\n' >>"$work/tofcli.h2m"
help2man -N -s 1 -S "$source_label" -m "$manual" -n "ToF Workbench without a display" \
  -i "$work/tofcli.h2m" -o "$out.tmp/tofcli.1" "$work/tofcli"

# The workbench answers --help without a display (Qt's offscreen platform); its usage line
# names argv[0], so it runs under its installed name.
{
  echo '#!/bin/bash'
  echo "case \"\$1\" in --version) echo 'tofworkbench $version'; exit 0;; esac"
  printf 'exec -a tofworkbench %q "$@"\n' "$workbench"
} >"$work/tofworkbench"
chmod +x "$work/tofworkbench"
printf '[SEE ALSO]\ntofcli(1)\n' >"$work/tofworkbench.h2m"
env -u DISPLAY -u WAYLAND_DISPLAY QT_QPA_PLATFORM=offscreen \
  help2man -N -s 1 -S "$source_label" -m "$manual" -n "label ToF and colour recordings and train per-pixel random forests" \
  -i "$work/tofworkbench.h2m" -o "$out.tmp/tofworkbench.1" "$work/tofworkbench"

rm -rf "$out" && mv "$out.tmp" "$out"
echo "tof_man_pages: $(ls "$out" | wc -l) pages in $out"
