#!/usr/bin/env bash
# The paper's Figs. 10-11: purely rotational goals for each object, several trials each, and the table of
# final orientation error, planning time, total time and successes per object.
#
#   scripts/fig11.sh [--trials N] [--seed S] [--objects LIST] [--out DIR] [launch.sh options...]
#
# Defaults: 5 trials (the paper's), seed 1, objects cube,sphere,truck,bunny,duck, out runs/fig11-<time>.
# Trial k of an object runs with --seed S+k and a goal drawn from that seed, within what the object's
# gait does (controller/modes/README.md):
#   cube                 from face A to a face drawn from B-F;
#   sphere               a yaw drawn within +-90 deg, then a roll about hand x within +-90 deg;
#   truck, duck, bunny   a yaw drawn within +-50 deg (their gaits only yaw, within the palm's range).
# Each trial is a ./launch.sh run (default --clock sim) in DIR/<object>-<k>; other options go to it. The
# table is build/bin/summarize_runs over the trials (also in DIR/fig11.txt and DIR/fig11.csv, and each
# trial's final error plotted per object in DIR/fig11.png); its last
# line is runs= success= drops= unreadable= mean_err_deg= max_err_deg= mean_plan_s= mean_total_s=.
# Ctrl-C ends the trial under way (its results are still written) and prints the table of those run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

trials=5 seed=1 objects=cube,sphere,truck,bunny,duck out=""
rest=()
while [ $# -gt 0 ]; do
  case "$1" in
    --trials|--seed|--objects|--out)
      [ $# -ge 2 ] || { echo "fig11.sh: $1 needs a value" >&2; exit 2; }
      declare "${1#--}=$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) rest+=("$1"); shift ;;
  esac
done
[[ "$trials" =~ ^[0-9]+$ ]] && [ "$trials" -ge 1 ] && [ "$trials" -le 100 ] ||
  { echo "fig11.sh: --trials must be 1-100" >&2; exit 2; }
[[ "$seed" =~ ^[0-9]{1,15}$ ]] || { echo "fig11.sh: --seed must be a non-negative integer of at most 15 digits" >&2; exit 2; }
IFS=, read -r -a object_list <<< "$objects"
[ ${#object_list[@]} -ge 1 ] || { echo "fig11.sh: --objects is empty" >&2; exit 2; }
for o in "${object_list[@]}"; do
  case "$o" in cube|sphere|truck|duck|bunny) ;; *) echo "fig11.sh: unknown object '$o' (cube, sphere, truck, duck, bunny)" >&2; exit 2 ;; esac
done
. "$here/scripts/trials_lib.sh"
trials_check_rest fig11.sh "is chosen per trial here; run ./launch.sh for a single task" "${rest[@]+"${rest[@]}"}"
[ -n "$out" ] || out="$here/runs/fig11-$(date +%Y%m%d-%H%M%S)"
# Ctrl-C stops the current trial (launch.sh writes its results) and prints the table of those run so far.
trials_prepare fig11.sh "$out" "${rest[@]+"${rest[@]}"}"

# A uniform draw in [0, 1) from (seed, trial, k): a 64-bit mix in shell arithmetic, so the goals are the
# same on every machine (awk's rand() differs between awk implementations).
draw() {
  local x=$(( ($1 * 6364136223846793005 + $2 * 1442695040888963407 + $3 * 2862933555777941757 + 12345) & 0x7fffffffffffffff ))
  x=$(( (x ^ (x >> 29)) * 3935559000370003845 & 0x7fffffffffffffff ))
  x=$(( x ^ (x >> 32) ))
  awk -v v="$(( x % 1000000 ))" 'BEGIN { printf "%.6f", v / 1e6 }'
}

goal_for() {  # object trial_seed -> launch.sh task options
  local object=$1 s=$2
  case "$object" in
    cube)
      local faces=(B C D E F) u
      u=$(draw "$s" 1 1)
      echo "--start A --goal ${faces[$(awk -v u="$u" 'BEGIN { printf "%d", u * 5 }')]}" ;;
    sphere)
      local yaw roll
      yaw=$(awk -v u="$(draw "$s" 2 1)" 'BEGIN { printf "%.1f", (2 * u - 1) * 90 }')
      roll=$(awk -v u="$(draw "$s" 2 2)" 'BEGIN { printf "%.1f", (2 * u - 1) * 90 }')
      # Yaw about hand z first, then roll about hand x: q = qx(roll) * qz(yaw).
      echo "--goal $(awk -v y="$yaw" -v r="$roll" 'BEGIN { d = atan2(0, -1) / 360; cy = cos(y * d); sy = sin(y * d);
        cr = cos(r * d); sr = sin(r * d); printf "%.6f,%.6f,%.6f,%.6f", cr * cy, sr * cy, -sr * sy, cr * sy }') # yaw $yaw roll $roll" ;;
    *)
      local yaw
      yaw=$(awk -v u="$(draw "$s" 3 1)" 'BEGIN { printf "%.1f", (2 * u - 1) * 50 }')
      echo "--goal $(awk -v y="$yaw" 'BEGIN { d = atan2(0, -1) / 360; printf "%.6f,0,0,%.6f", cos(y * d), sin(y * d) }') # yaw $yaw" ;;
  esac
}

bin="${FG_BUILD_DIR:-$here/build}/bin"
dirs=()
n=0 total=$(( ${#object_list[@]} * trials ))
for object in "${object_list[@]}"; do
  for ((k = 0; k < trials; k++)); do
    s=$(( seed + k ))
    spec=$(goal_for "$object" "$s")
    task=${spec%%#*}; task=${task% }
    what=${spec#*#}
    [ "$what" = "$spec" ] && what=""
    dir="$out/$object-$k"
    n=$(( n + 1 ))
    # shellcheck disable=SC2086  # the task options are words
    if "$here/launch.sh" "${clock[@]+"${clock[@]}"}" --no-build --object "$object" $task --seed "$s" --out "$dir" \
         "${rest[@]+"${rest[@]}"}" > "$dir.log" 2>&1; then rc=0; else rc=$?; fi
    last=$(grep -E '^\[launch\] success=' "$dir.log" | tail -1 | sed 's/^\[launch\] //' | cut -d' ' -f1-2 || true)
    [ -n "$last" ] || last="exit code $rc: $(grep -E 'ERROR|error' "$dir.log" | tail -1 || true)"
    echo "[fig11] $n/$total $object seed $s${what:+ ($(echo "$what" | sed 's/^ *//'))} ${task}: $last"
    dirs+=("$dir")
    if [ $interrupted -eq 1 ]; then echo "[fig11] interrupted: the table of the $n trials run"; break 2; fi
  done
done
echo
"$bin/summarize_runs" "${dirs[@]}" --csv "$out/fig11.csv" --png "$out/fig11.png" | tee "$out/fig11.txt"
