#!/usr/bin/env bash
# Makes a fresh run folder and prints its absolute path:
#
#   scripts/new_run_dir.sh RUNS_DIR OBJECT      ->  RUNS_DIR/<UTC yyyymmdd-hhmmss>-OBJECT[-N]
#
# Two runs started in the same second get folders of their own: mkdir is atomic, so the first takes the
# name and the next tries -2, -3, ... (three launches at once had written into one folder and their
# summaries were lost). Exit 3 if no folder can be made.
set -u
if [ $# -ne 2 ] || [ -z "$1" ] || [ -z "$2" ]; then
  echo "usage: scripts/new_run_dir.sh RUNS_DIR OBJECT" >&2; exit 2
fi
runs=$1 object=$2
if ! mkdir -p "$runs" 2>/dev/null; then
  echo "new_run_dir.sh: cannot make '$runs'" >&2; exit 3
fi
base="$runs/$(date -u +%Y%m%d-%H%M%S)-$object"
dir=$base
for n in $(seq 2 100); do
  if mkdir "$dir" 2>/dev/null; then
    (cd "$dir" && pwd)
    exit 0
  fi
  dir="$base-$n"
done
echo "new_run_dir.sh: cannot make a run folder '$base' (or -2 to -99)" >&2
exit 3
