#!/usr/bin/env bash
# scripts/fig11.sh end to end on one trial each of two objects (lockstep): every trial leaves its run
# folder and summary, the table names both objects, the CSV has a row per trial and the last line is
# the key=value figures over all of them; bad flags are refused with exit code 2 before anything runs.
set -u
root="$1"; build="$2"
export FG_BUILD_DIR="$build"
fail=0
for bad in "--trials 0" "--objects cube,teapot" "--goal B" "--seed x"; do
  # shellcheck disable=SC2086
  "$root/scripts/fig11.sh" $bad >/dev/null 2>&1
  rc=$?
  [ $rc -eq 2 ] || { echo "fig11.sh $bad: exit code $rc, not 2"; fail=1; }
done
out=$(mktemp -d)
url="udpm://239.255.76.72:$((7700 + $$ % 200))?ttl=0"
"$root/scripts/fig11.sh" --no-build --trials 1 --seed 3 --objects truck,cube --out "$out" --lcm-url "$url" \
  >"$out/fig11.out" 2>&1
rc=$?
last=$(tail -1 "$out/fig11.out")
echo "fig11.sh exit $rc; last line: $last"
[ $rc -eq 0 ] || { echo "fig11.sh exited $rc"; cat "$out/fig11.out"; fail=1; }
for d in truck-0 cube-0; do
  [ -f "$out/$d/summary.json" ] || { echo "no $d/summary.json"; fail=1; }
done
grep -qE '^truck +1/1 ' "$out/fig11.out" || { echo "the table has no truck row with 1/1"; fail=1; }
grep -qE '^cube +1/1 ' "$out/fig11.out" || { echo "the table has no cube row with 1/1"; fail=1; }
[ "$(wc -l < "$out/fig11.csv")" -eq 3 ] || { echo "fig11.csv has not a header and 2 rows"; fail=1; }
[ -s "$out/fig11.png" ] || { echo "no fig11.png"; fail=1; }
[[ "$last" =~ ^runs=2\ success=2\ drops=0\ unreadable=0\ mean_err_deg=[0-9.]+\ max_err_deg=[0-9.]+\ mean_plan_s=[0-9.]+\ mean_total_s=[0-9.]+$ ]] ||
  { echo "last line is not the figures of 2 successful trials"; cat "$out/fig11.out"; fail=1; }
[ $fail -eq 0 ] && rm -rf "$out"
exit $fail
