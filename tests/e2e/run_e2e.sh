#!/usr/bin/env bash
# End to end: the four processes (sim_driver, tracker_sim, planner, controller) as separate processes
# over a real LCM bus (UDP multicast, ttl=0, a port of this test's own), in lockstep, on a small rotation.
# Passes if the run's summary.json (scored from simulator truth) says success and the tracker was never
# more than 10 deg off, and the controller logged the mode library's decisions (--trace-modes).
set -u
. "$(dirname "$0")/e2e_lib.sh"
root="$1"; build="$2"; shift 2
out=$(mktemp -d)
port=$((30000 + $$ % 20000))
export FG_BUILD_DIR="$build"
"$root/launch.sh" --no-build --clock sim --object cube --start A --goal 0.9848078,0,0,0.1736482 --seed 3 \
  --duration 240 --out "$out" --lcm-url "udpm://239.255.76.70:$port?ttl=0" --trace-modes "$@"
rc=$?
e2e_show_run "$out" 15
if [ $rc -ne 0 ]; then echo "e2e: launch.sh exited $rc"; exit 1; fi
grep -q '"success": true' "$out/summary.json" || { echo "e2e: not a success"; exit 1; }
# The tracker's worst error against the truth it rendered (its own scoring line): a lock on a wrong turn
# of the cube can still end in a success once the track is re-acquired, so it is checked on its own.
max_deg=$(grep -o 'max_deg=[0-9.]*' "$out/tracker_sim.log" | tail -n 1 | cut -d= -f2)
[ -n "$max_deg" ] || { echo "e2e: no tracker score line"; exit 1; }
awk -v m="$max_deg" 'BEGIN{exit !(m < 10)}' || { echo "e2e: tracker was $max_deg deg off at worst (limit 10)"; exit 1; }
# --trace-modes: the mode library's decisions are in the controller's log.
grep -q "modes: .*yaw stage 0" "$out/controller.log" || { echo "e2e: no mode library trace in controller.log"; exit 1; }
# Rescored from the run folder alone, as the README says (score_run --log DIR/run.lcmlog --out DIR), the
# run scores as launch.sh scored it: the controller's result and the task are read from the folder (it once
# scored the success a failure, "the controller wrote no result", and overwrote its summary.json).
first=$(grep -o '"final_err_deg": [0-9.]*' "$out/summary.json")
"$build/bin/score_run" --log "$out/run.lcmlog" --out "$out" > "$out/rescore.txt" 2>&1 \
  || { cat "$out/rescore.txt"; echo "e2e: the rescore is not a success"; exit 1; }
grep -q '"success": true' "$out/summary.json" || { echo "e2e: the rescored summary is not a success"; exit 1; }
[ "$(grep -o '"final_err_deg": [0-9.]*' "$out/summary.json")" = "$first" ] \
  || { echo "e2e: rescored $(grep -o '"final_err_deg": [0-9.]*' "$out/summary.json"), launch.sh scored $first"; exit 1; }
rm -rf "$out"
echo "e2e: success"
