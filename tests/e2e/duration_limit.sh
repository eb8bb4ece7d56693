#!/usr/bin/env bash
# A run cut off by --duration is scored, and its summary says the launcher's time limit stopped it (the
# controller alone would only say it was interrupted, as for a Ctrl-C), also when the folder is rescored.
# Lockstep, a 2 s limit.
set -u
root="$1"; build="$2"
export FG_BUILD_DIR="$build"
out=$(mktemp -d)
url="udpm://239.255.76.74:$((7700 + $$ % 200))?ttl=0"
"$root/launch.sh" --no-build --clock sim --duration 2 --out "$out/run" --lcm-url "$url" >"$out/launch.out" 2>&1
rc=$?
fail=0
[ $rc -eq 1 ] || { echo "launch.sh exited $rc, not 1 (not a success)"; fail=1; }
grep -q '^\[launch\] time limit of 2 s reached' "$out/launch.out" || { echo "launch.sh did not say its limit was reached"; fail=1; }
grep -q '"reason": "user_stop: interrupted; the launcher stopped the run: its --duration limit of 2 s"' "$out/run/summary.json" ||
  { echo "the summary does not name the time limit:"; grep '"reason"' "$out/run/summary.json"; fail=1; }
[ -s "$out/run/trajectory.csv" ] || { echo "no trajectory.csv"; fail=1; }
# A rescore of the folder keeps what only the launcher knew (the summary beside the log records it).
"$build/bin/score_run" --log "$out/run/run.lcmlog" --out "$out/rescored" >"$out/rescore.out" 2>&1
want=$(grep '"reason"' "$out/run/summary.json")
got=$(grep '"reason"' "$out/rescored/summary.json" 2>/dev/null)
[ -n "$want" ] && [ "$got" = "$want" ] || { echo "the rescore's reason differs: $got"; fail=1; }
# A new run into the same folder is not scored with the earlier run's record.
"$root/launch.sh" --no-build --clock sim --out "$out/run" --lcm-url "$url" >"$out/launch2.out" 2>&1
grep -q '"reason": "goal reached"' "$out/run/summary.json" && ! grep -q stopped_by "$out/run/summary.json" ||
  { echo "the second run into the folder kept the first one's record:"; grep '"reason"' "$out/run/summary.json"; fail=1; }
if [ $fail -eq 0 ]; then echo "cut off by --duration 2: scored, and the summary says why"; rm -rf "$out"; else cat "$out/launch.out"; fi
exit $fail
