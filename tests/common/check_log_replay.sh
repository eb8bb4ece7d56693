#!/usr/bin/env bash
# lcm-logger records a bus into a file and lcm-logplayer replays it: every message comes back.
set -u
bin="$1"
dir=$(mktemp -d)
port=$((25000 + $$ % 20000))
url="udpm://239.255.76.71:$port?ttl=0"
lcm-logger --lcm-url="$url" --quiet --flush-interval=100 --force "$dir/run.lcmlog" &
logger=$!
sleep 0.5
"$bin/fg_bus_probe" --lcm-url "$url" publish --count 50 --rate 200 || exit 1
sleep 0.5
kill -INT $logger; wait $logger
[ -s "$dir/run.lcmlog" ] || { echo "empty log"; exit 1; }
"$bin/fg_bus_probe" --lcm-url "$url" count --seconds 3 >"$dir/count.txt" &
counter=$!
sleep 0.5
lcm-logplayer --lcm-url="$url" "$dir/run.lcmlog"
wait $counter
cat "$dir/count.txt"
grep -q '^received=50$' "$dir/count.txt" || { echo "replay did not deliver all 50 messages"; exit 1; }
rm -rf "$dir"
