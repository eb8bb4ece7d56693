#!/usr/bin/env bash
# A Ctrl-C at a terminal signals every process of the foreground group at once, launch.sh's own sleep and
# grep included. The run must still stop every process and write its results (summary.json with the
# reason user_stop, the scored trajectory) instead of dying with the helpers. Lockstep, interrupted
# during the grasp; launch.sh runs in a process group of its own with SIGINT at its default, as a
# terminal would start it (perl: a shell's background job would inherit SIGINT ignored).
set -u
root="$1"; build="$2"
export FG_BUILD_DIR="$build"
out=$(mktemp -d)
url="udpm://239.255.76.73:$((7700 + $$ % 200))?ttl=0"
setsid perl -e '$SIG{INT} = "DEFAULT"; exec @ARGV' "$root/launch.sh" --no-build --clock sim --out "$out/run" \
  --lcm-url "$url" >"$out/launch.out" 2>&1 &
leader=$!
# Interrupt once the controller is running (its log has a progress line).
for _ in $(seq 1 100); do
  grep -q 'progress' "$out/run/controller.log" 2>/dev/null && break
  sleep 0.1
done
kill -INT -- "-$leader"
for _ in $(seq 1 300); do kill -0 "$leader" 2>/dev/null || break; sleep 0.1; done
fail=0
if kill -0 "$leader" 2>/dev/null; then echo "launch.sh still runs 30 s after the Ctrl-C"; kill -KILL -- "-$leader"; fail=1; fi
left=$(pgrep -f -- "--lcm-url $url" || true)
[ -z "$left" ] || { echo "processes left running: $left"; pkill -KILL -f -- "--lcm-url $url"; fail=1; }
grep -q '^\[launch\] interrupted: stopping every process' "$out/launch.out" || { echo "launch.sh did not say it was interrupted"; fail=1; }
grep -q '"reason": "user_stop' "$out/run/summary.json" 2>/dev/null || { echo "no summary.json with reason user_stop"; tail -5 "$out/launch.out"; fail=1; }
[ -s "$out/run/trajectory.csv" ] || { echo "no trajectory.csv"; fail=1; }
[ -s "$out/run/run.lcmlog" ] || { echo "no run.lcmlog"; fail=1; }
if [ $fail -eq 0 ]; then echo "interrupted at a terminal: every process stopped, the results written"; rm -rf "$out"; fi
exit $fail
