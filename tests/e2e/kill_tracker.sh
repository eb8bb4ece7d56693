#!/usr/bin/env bash
# Killing the tracker mid-run (real time) makes the controller stop commanding motion within 100 ms and
# say why. Measured in wall time: from just before the kill to the timestamp of the controller's STOP
# line (both UTC, millisecond resolution), so the figure is an upper bound.
set -u
root="$1"; build="$2"
out=$(mktemp -d)
port=$((30000 + ($$ * 7) % 20000))
url="udpm://239.255.76.74:$port?ttl=0"
export FG_BUILD_DIR="$build"
"$root/launch.sh" --no-build --clock real --duration 60 --out "$out" --lcm-url "$url" >"$out/launch.out" 2>&1 &
launch=$!
for _ in $(seq 1 300); do
  grep -q "goal 1/1" "$out/controller.log" 2>/dev/null && break
  sleep 0.1
done
grep -q "goal 1/1" "$out/controller.log" 2>/dev/null || { echo "the controller never started its goal"; cat "$out"/*.log; kill $launch; exit 1; }
sleep 1
kill_ms=$(date -u +%s%3N)
pkill -KILL -f "tracker_sim --lcm-url udpm://239.255.76.74:$port" || { echo "no tracker to kill"; kill $launch; exit 1; }
wait $launch
line=$(grep "STOP (stale_pose)" "$out/controller.log")
echo "controller: $line"
[ -n "$line" ] || { echo "the controller did not stop on a stale pose"; tail -20 "$out/controller.log"; exit 1; }
stop_ms=$(date -u -d "$(date -u -d "@$((kill_ms / 1000))" +%F) ${line%% *}" +%s%3N)
[ "$stop_ms" -lt "$kill_ms" ] && [ $((kill_ms - stop_ms)) -gt 43200000 ] && stop_ms=$((stop_ms + 86400000))  # past midnight
age=$((stop_ms - kill_ms))
grep -q '"reason": "stale_pose' "$out/controller_result.json" || { echo "no stale_pose reason in the result"; exit 1; }
if [ "$age" -gt 100 ]; then echo "stopped $age ms after the kill: more than 100 ms"; exit 1; fi
rm -rf "$out"
echo "stopped $age ms after the tracker was killed"
