#!/usr/bin/env bash
# Installs the project's build and run dependencies from Debian (bookworm) packages.
# Idempotent: packages already present are skipped; nothing is downloaded when all are there.
# Exit codes: 0 all present, 1 an install failed (the failing packages are named), 2 not root and no sudo.
set -euo pipefail

# One list, grouped by what needs it. Keep in step with docs/ARCHITECTURE.md "Dependencies".
PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # geometry, physics, messaging, images, collision
  libeigen3-dev libmujoco-dev libmujoco-samples libgl-dev libglu1-mesa-dev
  liblcm-dev liblcm-bin liblcm-java libglib2.0-dev
  libopencv-dev libopencv-contrib-dev libfcl-dev
  # small libraries
  libnanoflann-dev libcli11-dev nlohmann-json3-dev libassimp-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # assets
  assimp-testmodels
  # monitoring (lcm-spy types jar and plots), offscreen rendering
  default-jdk-headless libjchart2d-java xvfb xauth
)

# npm (for the bunny asset) conflicts with a Node.js that did not come from Debian: take Debian's only
# when no npm is on the PATH at all.
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "[deps] all ${#PACKAGES[@]} Debian packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "[deps] ERROR: missing packages (${missing[*]}) and not root, no sudo" >&2; exit 2; fi
fi

echo "[deps] installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
stamp=/var/lib/apt/periodic/fg-update-stamp
if [ ! -d /var/lib/apt/lists/partial ] || [ -z "$(ls -A /var/lib/apt/lists 2>/dev/null | grep -v partial | grep -v lock)" ] || [ ! -f "$stamp" ]; then
  if ! $SUDO apt-get update -q; then
    echo "[deps] ERROR: apt-get update failed (no access to Debian's package archive?)" >&2; exit 1
  fi
  $SUDO mkdir -p "$(dirname "$stamp")" && $SUDO touch "$stamp" || true
fi
if ! $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"; then
  echo "[deps] apt-get install failed as a batch; retrying one by one to name the culprit" >&2
  failed=()
  for p in "${missing[@]}"; do
    $SUDO apt-get install -y -q --no-install-recommends "$p" >/dev/null 2>&1 || failed+=("$p")
  done
  if [ ${#failed[@]} -gt 0 ]; then
    echo "[deps] ERROR: could not install: ${failed[*]}" >&2
    echo "[deps]   check 'apt-cache policy <name>' for each; the build needs all of them" >&2
    exit 1
  fi
fi
echo "[deps] done"
