#!/usr/bin/env bash
# The duck yawed 25 deg by the palm, the whole stack in lockstep: the tracker follows it gripped by the
# fingers within a degree on average (with the photometric term it was 2.1-2.7 deg off and the run could end
# 5-6 deg from the goal), and tracker_replay, run on the run's own log, reproduces the live tracker's score.
set -u
. "$(dirname "$0")/e2e_lib.sh"
root="$1"; build="$2"; shift 2
out=$(mktemp -d)
port=$((30000 + ($$ + 7) % 20000))
export FG_BUILD_DIR="$build"
"$root/launch.sh" --no-build --clock sim --object duck --goal 0.976296,0,0,0.216440 --seed 2 \
  --duration 120 --out "$out" --lcm-url "udpm://239.255.76.71:$port?ttl=0" "$@"
rc=$?
e2e_show_run "$out" 8
fail() { echo "e2e: $*"; exit 1; }
[ $rc -eq 0 ] || fail "launch.sh exited $rc"
grep -q '"success": true' "$out/summary.json" || fail "not a success"
live=$(grep -o 'score: .*' "$out/tracker_sim.log" | tail -n 1)
live_mean=$(echo "$live" | grep -o 'mean_deg=[0-9.]*' | cut -d= -f2)
[ -n "$live_mean" ] || fail "no tracker score line"
awk -v m="$live_mean" 'BEGIN{exit !(m < 1.0)}' || fail "the tracker was $live_mean deg off on average (limit 1)"
replay=$("$build/bin/tracker_replay" --log "$out/run.lcmlog" | tail -n 1)
echo "--- tracker_replay: $replay"
replay_mean=$(echo "$replay" | grep -o ' mean_deg=[0-9.]*' | cut -d= -f2)
tracked=$(echo "$replay" | grep -o 'tracked=[0-9]*' | cut -d= -f2)
[ -n "$replay_mean" ] && [ "${tracked:-0}" -gt 100 ] || fail "tracker_replay gave no figures"
awk -v a="$replay_mean" -v b="$live_mean" 'BEGIN{d=a-b; if(d<0)d=-d; exit !(d < 0.3)}' \
  || fail "the replay's mean error $replay_mean deg is not the live tracker's $live_mean deg"
# Told another object than the log's, it renders nothing and says so (exit 3), after its figures line.
"$build/bin/tracker_replay" --log "$out/run.lcmlog" --object cube > "$out/wrong.txt" 2>&1
wrong_rc=$?
[ $wrong_rc -eq 3 ] && grep -q "could be rendered" "$out/wrong.txt" \
  || fail "tracker_replay --object cube on a duck log exited $wrong_rc: $(tail -n 2 "$out/wrong.txt")"
rm -rf "$out"
echo "e2e: success"
