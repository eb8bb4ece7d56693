#!/usr/bin/env bash
# summarize_runs' exit codes: 3 when no folder holds a readable summary, 2 for a bad flag or a --csv file
# or --png file it cannot write (the table still printed), 0 otherwise, with the CSV written.
set -u
bin="$1"
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
mkdir -p "$d/run"
echo '{"object": "cube", "goal": "B", "success": true, "final_err_deg": 1.5, "total_time_s": 20}' > "$d/run/summary.json"
fail=0
expect() {  # code, args...
  local want="$1"; shift
  "$bin" "$@" > "$d/out" 2>&1
  local rc=$?
  if [ "$rc" -ne "$want" ]; then echo "summarize_runs $*: exit code $rc, not $want"; cat "$d/out"; fail=1; fi
}
expect 3 "$d/nothing_here"
expect 2 --no-such-flag
expect 2 "$d/run" --csv "$d/no_such_dir/table.csv"
grep -q '^runs=1 success=1 ' "$d/out" || { echo "the table was not printed with the CSV unwritable"; fail=1; }
expect 2 "$d/run" --png "$d/no_such_dir/runs.png"
expect 0 "$d/run" --csv "$d/table.csv" --png "$d/runs.png"
[ "$(wc -l < "$d/table.csv")" -eq 2 ] || { echo "the CSV has not a header and one row"; fail=1; }
[ -s "$d/runs.png" ] || { echo "no PNG written"; fail=1; }
[ $fail -eq 0 ] && echo "summarize_runs exit codes: 3, 2, 2, 2, 0 as expected"
exit $fail
