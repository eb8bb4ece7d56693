#!/usr/bin/env bash
# Runs the whole test suite: installs what is missing, builds incrementally, runs ctest.
# Extra arguments go to ctest (e.g. ./test.sh -L planner, ./test.sh -R Lockstep).
set -euo pipefail
case "${1:-}" in
  -h|--help)
    cat <<'USAGE'
Usage: ./test.sh [ctest arguments]

Installs what is missing, builds incrementally and runs the whole test suite with ctest. Arguments go to
ctest: ./test.sh -L planner (one area's tests; labels: common, planner, sim_driver, tracker_sim, modes,
controller, hw_driver, e2e), ./test.sh -R Lockstep (tests by name), ./test.sh -N (list them).
Environment: FG_BUILD_DIR (build folder, default build/), FG_JOBS (parallel tests, default nproc),
CI=true (warnings as errors).
USAGE
    exit 0 ;;
esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="${FG_BUILD_DIR:-$root/build}"
"$root/scripts/build.sh"
"$root/scripts/net_setup.sh" || true
cd "$build"
echo "[test] running ctest"
ctest --output-on-failure --timeout 600 -j "${FG_JOBS:-$(nproc)}" "$@"
