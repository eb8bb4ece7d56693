#!/usr/bin/env bash
# A stalled machine (real time): the tracker, then the simulated hand, stop for 150 ms mid-run (SIGSTOP,
# as a loaded 2-core VM stalls every process). The controller holds the grasp through each stall, resumes
# the paused action and still reaches the goal; the holds are counted in the result and the summary.
set -u
. "$(dirname "$0")/realtime_lib.sh"
fail() { echo "$1"; tail -20 "$out/controller.log"; kill $launch 2>/dev/null; wait $launch 2>/dev/null; exit 1; }
e2e_start_realtime "$1" "$2" 75
stall() {  # process name: stop it for 150 ms
  local pids
  pids=$(pgrep -f "$1 --lcm-url ${url%%\?*}") || fail "no $1 to stall"
  kill -STOP $pids; sleep 0.15; kill -CONT $pids
}
sleep 2
stall tracker_sim
sleep 3
stall sim_driver
wait $launch
grep -q "HOLD: " "$out/controller.log" || fail "the controller never held"
grep -q "the action resumes" "$out/controller.log" || fail "the controller never resumed"
grep -q '"success": true' "$out/summary.json" || fail "the run failed: $(grep '"reason"' "$out/summary.json")"
holds=$(grep -o '"holds": [0-9]*' "$out/summary.json" | grep -o '[0-9]*$')
[ "${holds:-0}" -ge 1 ] || fail "summary.json counts no hold"
grep "HOLD: \|the action resumes" "$out/controller.log" | sed 's/^/controller: /'
echo "held $holds time(s) through two 150 ms stalls and reached the goal: $(grep -o '"final_err_deg": [0-9.]*' "$out/summary.json")"
rm -rf "$out"
