#!/usr/bin/env bash
# scripts/fig8.sh end to end on two trials (lockstep): each trial leaves its run folder, fig8.png holds
# both trajectories and their mean (plot_trajectories says so), the CSV has a row per trial, both trials
# succeed (the translation's tilt taken out in place) and the last line is the key=value figures; bad
# flags are refused with exit code 2 before anything runs.
set -u
root="$1"; build="$2"
export FG_BUILD_DIR="$build"
fail=0
for bad in "--trials 0" "--goal C" "--translate 0,0.01,0" "--seed x"; do
  # shellcheck disable=SC2086
  "$root/scripts/fig8.sh" $bad >/dev/null 2>&1
  rc=$?
  [ $rc -eq 2 ] || { echo "fig8.sh $bad: exit code $rc, not 2"; fail=1; }
done
out=$(mktemp -d)
url="udpm://239.255.76.78:$((7700 + $$ % 200))?ttl=0"
"$root/scripts/fig8.sh" --no-build --trials 2 --seed 5 --out "$out" --lcm-url "$url" >"$out/fig8.out" 2>&1
rc=$?
last=$(tail -1 "$out/fig8.out")
echo "fig8.sh exit $rc; last line: $last"
[ $rc -eq 0 ] || { echo "fig8.sh exited $rc"; cat "$out/fig8.out"; fail=1; }
for d in trial-0 trial-1; do
  [ -f "$out/$d/summary.json" ] || { echo "no $d/summary.json"; fail=1; }
done
grep -qE '^runs=2 plotted=2 mean_until_s=[0-9.]+$' "$out/fig8.out" || { echo "plot_trajectories did not plot both"; fail=1; }
[ -s "$out/fig8.png" ] || { echo "no fig8.png"; fail=1; }
[ "$(wc -l < "$out/fig8.csv")" -eq 3 ] || { echo "fig8.csv has not a header and 2 rows"; fail=1; }
grep -q "a roll of .* in place" "$out/trial-0/controller.log" || { echo "trial 0 had no roll in place"; fail=1; }
[[ "$last" =~ ^runs=2\ success=2\ drops=0\ unreadable=0\ mean_err_deg=[0-9.]+\ max_err_deg=[0-9.]+\ mean_plan_s=[0-9.]+\ mean_total_s=[0-9.]+$ ]] ||
  { echo "last line is not the figures of 2 successful trials"; cat "$out/fig8.out"; fail=1; }
[ $fail -eq 0 ] && rm -rf "$out"
exit $fail
