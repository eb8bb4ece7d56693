#!/usr/bin/env bash
# Runs the whole test suite: installs what is missing, builds incrementally, runs ctest.
# Extra arguments go to ctest (e.g. ./test.sh -L planner, ./test.sh -R Lockstep).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="${FG_BUILD_DIR:-$root/build}"
"$root/scripts/build.sh"
"$root/scripts/net_setup.sh" || true
cd "$build"
echo "[test] running ctest"
ctest --output-on-failure --timeout 600 -j "${FG_JOBS:-$(nproc)}" "$@"
