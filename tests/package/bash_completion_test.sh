#!/usr/bin/env bash
# resources/tofcli.bash-completion against the built tofcli: commands, subcommands, options
# and an option's choices come from tofcli's --help, paths from the file system.
#   bash_completion_test.sh TOFCLI COMPLETION_FILE
set -euo pipefail
tofcli="$1"
# shellcheck disable=SC1090
source "$2"
bindir="$(mktemp -d)"
trap 'rm -rf "$bindir"' EXIT
ln -s "$(realpath "$tofcli")" "$bindir/tofcli"
PATH="$bindir:$PATH"
mkdir -p "$bindir/recordings/kitchen"

failed=0
expect() {  # WANT WORDS...: the completions of WORDS (the last one being typed) include WANT
  local want="$1"; shift
  COMP_WORDS=("$@"); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); COMPREPLY=()
  _tofcli
  if printf '%s\n' "${COMPREPLY[@]}" | grep -qxF -- "$want"; then
    echo "ok: [$*] -> ${COMPREPLY[*]}"
  else
    echo "FAIL: [$*] -> '${COMPREPLY[*]}', no '$want'"; failed=1
  fi
}
expect train tofcli tr
expect new tofcli project ""
expect list tofcli project l
expect models tofcli mo
expect --export tofcli models --ex
expect --classes tofcli project new --cl
expect --features tofcli train --fea
expect tabletop-objects tofcli synth -k ""
expect checkerboard tofcli synth --kind ch
expect segment tofcli objects s
expect "$bindir/recordings/kitchen" tofcli info "$bindir/recordings/"
exit $failed
