#!/usr/bin/env bash
# Opens lcm-spy decoding every project type. Debian's /usr/bin/lcm-spy passes -Xincgc, which Java 17
# rejects, so Spy is started directly with the project's types jar on the class path.
# Usage: scripts/lcm_spy.sh [--lcm-url URL] [--check]   (--check: verify the jar and exit, no window)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jar="${FG_BUILD_DIR:-$root/build}/share/java/fglcm_types.jar"
url=""
check=0
while [ $# -gt 0 ]; do
  case "$1" in
    --lcm-url) url="$2"; shift 2 ;;
    --check) check=1; shift ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) echo "lcm_spy.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -f "$jar" ] || { echo "lcm_spy.sh: $jar missing: run ./scripts/build.sh first" >&2; exit 3; }
cp="$jar:/usr/share/java/lcm.jar"
[ -f /usr/share/java/jchart2d.jar ] && cp="$cp:/usr/share/java/jchart2d.jar"
if [ "$check" -eq 1 ]; then
  n=$(jar tf "$jar" | grep -c '^fglcm/.*_t\.class$')
  java -cp "$cp" -Djava.awt.headless=true lcm.spy.Spy --help >/dev/null 2>&1 || true
  echo "types jar: $n types; lcm.spy.Spy class: $(unzip -l /usr/share/java/lcm.jar 2>/dev/null | grep -c 'lcm/spy/Spy.class' || echo '?')"
  exit 0
fi
args=()
[ -n "$url" ] && args=(--lcm-url "$url")
export CLASSPATH="$cp"
exec java -cp "$cp" lcm.spy.Spy "${args[@]}"
