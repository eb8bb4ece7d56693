#!/usr/bin/env bash
# Killing the tracker mid-run (real time) makes the controller stop commanding motion within 100 ms (it
# holds the grasp) and say why, then stop the task once the pose has stayed stale for stale_hold_ms.
# Measured in wall time: from just before the kill to the timestamps of the controller's HOLD and STOP
# lines (both UTC, millisecond resolution), so the figures are upper bounds.
set -u
. "$(dirname "$0")/realtime_lib.sh"
e2e_start_realtime "$1" "$2" 74
sleep 1
pids=$(pgrep -f "tracker_sim --lcm-url ${url%%\?*}") || { echo "no tracker to kill"; kill $launch; exit 1; }
# The time and the kill by bash builtins, with no process started between them: a date and a pkill
# (both at normal priority beside the stack's SCHED_FIFO loops) added 20-30 ms before the kill landed.
kill_us=${EPOCHREALTIME//[!0-9]/}
# shellcheck disable=SC2086
kill -KILL $pids
kill_ms=$((kill_us / 1000))
wait $launch
# Time of a controller log line (HH:MM:SS.mmm, UTC) in ms since the epoch, on the kill's day.
line_ms() {
  local ms
  ms=$(date -u -d "$(date -u -d "@$((kill_ms / 1000))" +%F) ${1%% *}" +%s%3N)
  [ "$ms" -lt "$kill_ms" ] && [ $((kill_ms - ms)) -gt 43200000 ] && ms=$((ms + 86400000))  # past midnight
  echo "$ms"
}
hold=$(grep -m1 "HOLD: newest pose" "$out/controller.log")
stop=$(grep "STOP (stale_pose)" "$out/controller.log")
echo "controller: $hold"
echo "controller: $stop"
[ -n "$hold" ] || { echo "the controller did not hold on a stale pose"; tail -20 "$out/controller.log"; exit 1; }
[ -n "$stop" ] || { echo "the controller did not stop on a stale pose"; tail -20 "$out/controller.log"; exit 1; }
hold_age=$(($(line_ms "$hold") - kill_ms))
stop_age=$(($(line_ms "$stop") - kill_ms))
grep -q '"reason": "stale_pose' "$out/controller_result.json" || { echo "no stale_pose reason in the result"; exit 1; }
# launch.sh records the exit in the summary and names it in the reason (killed: code 137).
grep -q '"process": "tracker_sim"' "$out/summary.json" && grep -q '"reason": "stale_pose.*tracker_sim exited with code 137' "$out/summary.json" \
  || { echo "the summary does not record the tracker's exit"; grep -A8 process_exits "$out/summary.json"; exit 1; }
# The hold stops commanding motion; the stop follows when the pose stays stale (stale_hold_ms, 1000 ms).
if [ "$hold_age" -gt 100 ]; then echo "held $hold_age ms after the kill: more than 100 ms"; exit 1; fi
if [ "$stop_age" -gt 1200 ]; then echo "stopped $stop_age ms after the kill: more than 1200 ms"; exit 1; fi
rm -rf "$out"
echo "held the grasp $hold_age ms and stopped $stop_age ms after the tracker was killed"
