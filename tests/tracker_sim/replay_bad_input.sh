#!/usr/bin/env bash
# tracker_replay on bad input: a missing log, a file that is not an LCM log, a log without SIM_TRUTH and a
# bad flag each end with a clear message and their exit code (3 unusable log, 2 bad flag), not a crash and
# not a line of figures passed off as a result.
set -u
bin="$1"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "replay_bad_input: $*"; exit 1; }
expect() {  # expect CODE PATTERN args...
  local code=$1 pattern=$2; shift 2
  local out rc
  out=$("$bin" "$@" 2>&1); rc=$?
  echo "[$rc] $*: $out" | head -n 3
  [ "$rc" -eq "$code" ] || fail "exit $rc, expected $code, for: $*"
  echo "$out" | grep -q -- "$pattern" || fail "no '$pattern' in the output for: $*"
}
expect 3 "cannot read LCM log" --log "$dir/missing.lcmlog"
head -c 4096 /dev/urandom > "$dir/noise.lcmlog"
expect 3 "no SIM_TRUTH" --log "$dir/noise.lcmlog"
: > "$dir/empty.lcmlog"
expect 3 "no SIM_TRUTH" --log "$dir/empty.lcmlog"
expect 2 "colour" --log "$dir/empty.lcmlog" --colour maybe
expect 2 "start" --log "$dir/empty.lcmlog" --start Q
expect 2 "log" --colour on
echo "replay_bad_input: ok"
