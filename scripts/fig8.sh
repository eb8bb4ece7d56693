#!/usr/bin/env bash
# The paper's Fig. 8: one planned task run several times, to see how repeatable it is. The cube goes
# from face A to face B, then 1.8 cm along -y (the paper ran it 8 times on the real hand).
#
#   scripts/fig8.sh [--trials N] [--seed S] [--out DIR] [launch.sh options...]
#
# Trial k is a ./launch.sh run with --seed S+k (default --clock sim, lockstep) in DIR/trial-k. Then:
# - DIR/fig8.png: every trial's truth trajectory, thin, and their mean, thick (build/bin/plot_trajectories);
# - DIR/fig8.txt and fig8.csv: the table (build/bin/summarize_runs).
# The last line is that table's: runs= success= drops= unreadable= mean_err_deg= max_err_deg=
# mean_plan_s= mean_total_s=. Defaults: 8 trials, seed 1, DIR runs/fig8-<time>.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

trials=8 seed=1 out=""
rest=()
while [ $# -gt 0 ]; do
  case "$1" in
    --trials|--seed|--out)
      [ $# -ge 2 ] || { echo "fig8.sh: $1 needs a value" >&2; exit 2; }
      declare "${1#--}=$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) rest+=("$1"); shift ;;
  esac
done
[[ "$trials" =~ ^[0-9]+$ ]] && [ "$trials" -ge 1 ] && [ "$trials" -le 100 ] ||
  { echo "fig8.sh: --trials must be 1-100" >&2; exit 2; }
[[ "$seed" =~ ^[0-9]{1,15}$ ]] || { echo "fig8.sh: --seed must be a non-negative integer of at most 15 digits" >&2; exit 2; }
. "$here/scripts/trials_lib.sh"
trials_check_rest fig8.sh "is the task's own here (A to B, then 1.8 cm along -y); run ./launch.sh for another task" \
  "${rest[@]+"${rest[@]}"}"
[ -n "$out" ] || out="$here/runs/fig8-$(date +%Y%m%d-%H%M%S)"
# Ctrl-C stops the current trial (launch.sh writes its results); the table and plot cover those run.
trials_prepare fig8.sh "$out" "${rest[@]+"${rest[@]}"}"

bin="${FG_BUILD_DIR:-$here/build}/bin"
dirs=()
for ((k = 0; k < trials; k++)); do
  s=$(( seed + k ))
  dir="$out/trial-$k"
  if "$here/launch.sh" "${clock[@]+"${clock[@]}"}" --no-build --object cube --start A --goal B \
       --translate 0,-0.018,0 --seed "$s" --out "$dir" "${rest[@]+"${rest[@]}"}" > "$dir.log" 2>&1; then rc=0; else rc=$?; fi
  last=$(grep -E '^\[launch\] success=' "$dir.log" | tail -1 | sed 's/^\[launch\] //' | cut -d' ' -f1-3 || true)
  [ -n "$last" ] || last="exit code $rc: $(grep -E 'ERROR|error' "$dir.log" | tail -1 || true)"
  echo "[fig8] $((k + 1))/$trials seed $s: $last"
  dirs+=("$dir")
  if [ $interrupted -eq 1 ]; then echo "[fig8] interrupted: the table of the $((k + 1)) trials run"; break; fi
done
echo
"$bin/plot_trajectories" "${dirs[@]}" --png "$out/fig8.png" \
  --title "Fig. 8: cube A to B, then 1.8 cm along -y (${#dirs[@]} trials, seeds $seed-$((seed + ${#dirs[@]} - 1)))" ||
  echo "[fig8] the trajectory plot was not written" >&2
"$bin/summarize_runs" "${dirs[@]}" --csv "$out/fig8.csv" | tee "$out/fig8.txt"
