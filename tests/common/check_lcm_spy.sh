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
xvfb-run -a timeout 8 "$root/scripts/lcm_spy.sh" --lcm-url "memq://" >"$log" 2>&1
rc=$?
if [ $rc -ne 124 ]; then echo "lcm-spy exited early with $rc:"; cat "$log"; rm -f "$log"; exit 1; fi
if grep -E -i 'exception|error|unrecognized' "$log"; then echo "lcm-spy reported an error"; rm -f "$log"; exit 1; fi
rm -f "$log"
echo "lcm-spy ran 8 s with $n types"
