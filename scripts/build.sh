#!/usr/bin/env bash
# Installs missing dependencies, then configures and builds incrementally into ./build (or $FG_BUILD_DIR).
# Used by ./launch.sh and ./test.sh. CI=true turns warnings into errors.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FG_BUILD_DIR:-$root/build}"

"$root/scripts/install_deps.sh"

werror=OFF
if [ "${CI:-}" = "true" ] || [ "${FG_WERROR:-}" = "ON" ]; then werror=ON; fi
generator=()
if [ ! -f "$build/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
echo "[build] configuring $build (warnings as errors: $werror)"
mkdir -p "$build"
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DFG_WERROR="$werror" \
  -DFG_AREAS="planner;sim_driver;tracker_sim;controller;hw_driver" >"$build/configure.log" 2>&1 || {
  cat "$build/configure.log" >&2
  echo "[build] ERROR: cmake configure failed (log above)" >&2
  exit 1
}
jobs="${FG_JOBS:-$(nproc)}"
echo "[build] building with $jobs jobs"
if ! cmake --build "$build" -j "$jobs"; then
  echo "[build] ERROR: build failed" >&2
  exit 1
fi
echo "[build] done: executables in $build/bin"
