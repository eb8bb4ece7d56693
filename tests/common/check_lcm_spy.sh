#!/usr/bin/env bash
# The monitoring command starts lcm-spy with the types jar: under a virtual display it must come up and
# keep running (timeout kills it, exit 124) without a Java error, and the jar must hold every type.
set -u
root="$1"; build="$2"
export FG_BUILD_DIR="$build"
n=$(jar tf "$build/share/java/fglcm_types.jar" | grep -c '^fglcm/[a-z_]*_t\.class$')
want=$(ls "$root"/lcmtypes/*.lcm | wc -l)
[ "$n" -eq "$want" ] || { echo "types jar holds $n types, lcmtypes/ has $want"; exit 1; }
if ! command -v xvfb-run >/dev/null 2>&1; then echo "xvfb-run missing"; exit 1; fi
log=$(mktemp)
rcfile=$(mktemp)
# lcm-spy's own status is kept apart from xvfb-run's: xvfb-run exits 5 when it cannot remove its
# temporary directory afterwards (seen once in a fresh clone's ./test.sh, after lcm-spy had run its 8 s).
xvfb-run -a sh -c 'timeout 8 "$0" --lcm-url "memq://"; echo $? > "$1"' "$root/scripts/lcm_spy.sh" "$rcfile" >"$log" 2>&1
xrc=$?
rc=$(cat "$rcfile")
rm -f "$rcfile"
if [ "$rc" != 124 ]; then echo "lcm-spy exited early with ${rc:-no status} (xvfb-run $xrc):"; cat "$log"; rm -f "$log"; exit 1; fi
[ $xrc -eq 0 ] || echo "note: xvfb-run exited $xrc after lcm-spy ran: $(grep 'xvfb-run:' "$log")"
if grep -v '^xvfb-run: ' "$log" | grep -E -i 'exception|error|unrecognized'; then
  echo "lcm-spy reported an error"; rm -f "$log"; exit 1
fi
rm -f "$log"
echo "lcm-spy ran 8 s with $n types"
