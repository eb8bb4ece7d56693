#!/usr/bin/env bash
# The hardware-in-the-loop path as a user launches it: `./launch.sh --driver hw` with no --port, in real
# time. sim_driver presents the simulated hand's motors as four XM430 servos on a pseudo-terminal, and
# hw_driver drives them through the Dynamixel protocol, as it would a real rig; the controller is the
# same process as ever. Passes if a small yaw goal is reached, the servo bus carried the run without a
# CRC error, and hw_driver confirmed torque off on every servo as the stack stopped (stopped together,
# sim_driver had gone first and none was confirmed).
set -u
. "$(dirname "$0")/e2e_lib.sh"
root="$1"; build="$2"; shift 2
out=$(mktemp -d)
port=$((30000 + ($$ + 7919) % 20000))
export FG_BUILD_DIR="$build"
"$root/launch.sh" --no-build --driver hw --object cube --start A --goal 0.9848078,0,0,0.1736482 --seed 4 \
  --duration 120 --out "$out" --lcm-url "udpm://239.255.76.76:$port?ttl=0" "$@"
rc=$?
e2e_show_run "$out" 12
fail() { echo "e2e: $*"; exit 1; }
[ $rc -eq 0 ] || fail "launch.sh exited $rc"
grep -q '"success": true' "$out/summary.json" || fail "not a success"
grep -q 'operating mode set to 5 (current-based position)' "$out/hw_driver.log" \
  || fail "hw_driver did not configure the servos"
line=$(grep -o 'servo bus instructions=[0-9]* replies=[0-9]* .*crc_errors=[0-9]*' "$out/sim_driver.log" | tail -n 1)
[ -n "$line" ] || fail "sim_driver printed no servo-bus line"
instr=$(echo "$line" | sed -E 's/.*instructions=([0-9]+).*/\1/')
[ "$instr" -gt 1000 ] || fail "only $instr instructions on the servo bus"
echo "$line" | grep -q 'crc_errors=0$' || fail "CRC errors on the servo bus: $line"
grep -q 'torque off confirmed on 4/4 servos' "$out/hw_driver.log" || fail "hw_driver did not confirm torque off on every servo"
rm -rf "$out"
echo "e2e: success"
