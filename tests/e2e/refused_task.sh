#!/usr/bin/env bash
# ./launch.sh refuses a task the controller would refuse (a cube goal no held orientation comes near, a
# yawed goal with a translation, a start tilted off its stand) before any process starts: exit code 2,
# the reason on stderr, and a summary.json that says why; a malformed goal, a bad --perturb schedule
# and an LCM URL that cannot be opened the same way, and a bus another stack is live on.
set -u
root="$1"; build="$2"
export FG_BUILD_DIR="$build"
fail=0
check() {  # name, expected reason fragment (after "KIND: "), launch.sh arguments...
  local name="$1" want="$2"; shift 2
  local out
  out=$(mktemp -d)
  "$root/launch.sh" --no-build --clock sim --out "$out" "$@" >"$out/launch.out" 2>&1
  local rc=$?
  if [ $rc -ne 2 ]; then echo "$name: launch.sh exited $rc, not 2"; cat "$out/launch.out"; fail=1; fi
  if ! grep -q '"success": false' "$out/summary.json" 2>/dev/null; then echo "$name: no failed summary.json"; fail=1; fi
  if ! grep -q "\"reason\": \"[a-z ]*: .*$want" "$out/summary.json" 2>/dev/null; then
    echo "$name: summary.json does not say '$want'"; cat "$out/summary.json" 2>/dev/null; fail=1
  fi
  if ls "$out"/*.log >/dev/null 2>&1; then echo "$name: processes were started:"; ls "$out"; fail=1; fi
  rm -rf "$out"
}
check unholdable_goal "cannot be held: .* 51.0 deg from it" --goal 0.17787,-0.86591,-0.20817,0.41860
check translation_loses_orientation "has a translation, which loses its orientation: .* 30.0 deg from it" \
  --goal 0.965926,0,0,0.258819 --translate 0,-0.018,0
check tilted_start "tilted 30.0 deg on the stand" --start 0.96593,0.25882,0,0 --goal B
check malformed_goal "is not a number" --goal 'a"b\c'
check bad_perturb_schedule "--perturb: bad schedule: 'garbage'" --goal B --perturb garbage
check bad_lcm_url "cannot open the LCM bus at 'garbage'" --goal B --lcm-url garbage
# Another stack's traffic (a stand-in: heartbeats on HAND_STATUS) on this run's bus.
url="udpm://239.255.76.71:$((7700 + $$ % 200))?ttl=0"
"$build/bin/fg_bus_probe" --lcm-url "$url" publish --channel HAND_STATUS --count 2000 --rate 200 >/dev/null 2>&1 &
probe=$!
sleep 0.3
check busy_bus "another stack is live on the LCM bus" --goal B --lcm-url "$url"
kill $probe 2>/dev/null; wait $probe 2>/dev/null
[ $fail -eq 0 ] && echo "refused tasks: all seven refused before anything started, with a summary.json"
exit $fail
