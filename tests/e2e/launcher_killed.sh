#!/usr/bin/env bash
# launch.sh killed outright (SIGKILL: no trap of its runs) leaves no process of its stack running: each was
# started with a parent-death signal (SIGTERM), which it handles as a Ctrl-C, so the controller still
# writes its result and the logger closes the log. Before, the stack ran on without it: a lockstep one
# kept its bus busy until someone killed it by hand.
set -u
root="$1"; build="$2"; shift 2
out=$(mktemp -d)
port=$((30000 + ($$ + 4409) % 20000))
export FG_BUILD_DIR="$build"
fail() { echo "e2e: $*"; cat "$out/launch.txt" 2>/dev/null | tail -n 20; exit 1; }
alive() { [ -e "/proc/$1" ] && ! grep -q '^[0-9]* (.*) Z' "/proc/$1/stat" 2>/dev/null; }
"$root/launch.sh" --no-build --clock sim --object cube --start A --goal B --seed 2 --duration 120 --out "$out" \
  --lcm-url "udpm://239.255.76.77:$port?ttl=0" > "$out/launch.txt" 2>&1 &
launcher=$!
for _ in $(seq 300); do grep -q "phase=" "$out/launch.txt" && break; sleep 0.1; done
grep -q "phase=" "$out/launch.txt" || { kill -KILL $launcher; fail "the task never started"; }
pids=$(sed -n 's/^\[launch\] started [a-z_-]* (pid \([0-9]*\)).*/\1/p' "$out/launch.txt")
[ "$(echo "$pids" | wc -w)" -ge 5 ] || { kill -KILL $launcher; fail "found only these processes: $pids"; }
kill -KILL $launcher
left=""
for _ in $(seq 100); do
  left=""
  for p in $pids; do alive "$p" && left="$left $p"; done
  [ -z "$left" ] && break
  sleep 0.1
done
if [ -n "$left" ]; then
  for p in $left; do echo "still running: $(tr '\0' ' ' < /proc/$p/cmdline | cut -c1-120)"; kill -KILL "$p"; done
  fail "the stack ran on after launch.sh was killed"
fi
[ -s "$out/controller_result.json" ] || fail "the controller wrote no result"
grep -q '"reason": "[a-z_]*:' "$out/controller_result.json" || fail "the result gives no reason"
[ -s "$out/run.lcmlog" ] || fail "no log"
rm -rf "$out"
echo "e2e: success"
