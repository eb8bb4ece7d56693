#!/usr/bin/env bash
# The paper's Fig. 9b: the face sequence F,A,B,C,D,E,F from F while the object is pushed along its least
# constrained dimensions, roll (a torque about hand x) and z (a force along hand z), 13 times.
#
#   scripts/fig9b.sh [--seed S] [--torque NM] [--force N] [--pulses K] [--every S] [launch.sh options...]
#
# Pulses start 5 s into the run, one every --every seconds (default 4), cycling +roll, -z, -roll, +z;
# torque pulses last 0.3 s, force pulses 0.2 s. Defaults: 0.004 N m and 0.5 N (a 14 deg roll of a cube
# swinging in the pinch; an 8 mm slip down during a hand-over). Other options go to launch.sh (default
# --clock sim). The launcher's summary (summary.json, its last line) says how it ended.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

seed=1 torque=0.004 force=0.5 pulses=13 every=4
rest=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seed|--torque|--force|--pulses|--every)
      [ $# -ge 2 ] || { echo "fig9b.sh: $1 needs a value" >&2; exit 2; }
      declare "${1#--}=$2"; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) rest+=("$1"); shift ;;
  esac
done
number='^[0-9]+([.][0-9]+)?$'
[[ "$torque" =~ $number ]] || { echo "fig9b.sh: --torque must be a non-negative number (N m)" >&2; exit 2; }
[[ "$force" =~ $number ]] || { echo "fig9b.sh: --force must be a non-negative number (N)" >&2; exit 2; }
[[ "$every" =~ $number ]] || { echo "fig9b.sh: --every must be a non-negative number (s)" >&2; exit 2; }
[[ "$pulses" =~ ^[0-9]+$ ]] && [ "$pulses" -ge 1 ] && [ "$pulses" -le 100 ] ||
  { echo "fig9b.sh: --pulses must be 1-100" >&2; exit 2; }
[[ "$seed" =~ ^[0-9]{1,18}$ ]] || { echo "fig9b.sh: --seed must be a non-negative integer of at most 18 digits" >&2; exit 2; }

schedule=""
for ((i = 0; i < pulses; i++)); do
  t=$(awk -v i="$i" -v e="$every" 'BEGIN { printf "%.2f", 5 + i * e }')
  case $((i % 4)) in
    0) p="0,0,0,$torque,0,0:0.3" ;;
    1) p="0,0,-$force:0.2" ;;
    2) p="0,0,0,-$torque,0,0:0.3" ;;
    3) p="0,0,$force:0.2" ;;
  esac
  schedule="$schedule${schedule:+;}$t:$p"
done
clock=(--clock sim)
for a in "${rest[@]+"${rest[@]}"}"; do [ "$a" = "--clock" ] && clock=(); done
echo "[fig9b] $pulses pulses: $schedule"
exec "$here/launch.sh" "${clock[@]}" --start F --sequence F,A,B,C,D,E,F --seed "$seed" --perturb "$schedule" \
  "${rest[@]+"${rest[@]}"}"
