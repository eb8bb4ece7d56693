#!/usr/bin/env bash
# scripts/new_run_dir.sh gives runs started in the same second folders of their own: eight at once into
# one runs folder make eight distinct, empty folders named <date>-<object>[-N], and a runs folder it
# cannot make is an error (exit 3), not a folder somewhere else.
set -euo pipefail
src=$1 tmp=$2
rm -rf "$tmp"
mkdir -p "$tmp"
for k in 1 2 3 4 5 6 7 8; do "$src/scripts/new_run_dir.sh" "$tmp/runs" cube > "$tmp/out.$k" & done
wait
sort "$tmp"/out.* > "$tmp/all"
n=$(sort -u "$tmp/all" | wc -l)
[ "$n" -eq 8 ] || { echo "8 runs got $n folders:"; cat "$tmp/all"; exit 1; }
while read -r d; do
  [ -d "$d" ] || { echo "not a folder: $d"; exit 1; }
  [[ "$(basename "$d")" =~ ^[0-9]{8}-[0-9]{6}-cube(-[0-9]+)?$ ]] || { echo "bad name: $d"; exit 1; }
  [ -z "$(ls -A "$d")" ] || { echo "not empty: $d"; exit 1; }
done < "$tmp/all"
[ "$(ls "$tmp/runs" | wc -l)" -eq 8 ] || { echo "extra folders in $tmp/runs"; ls "$tmp/runs"; exit 1; }
touch "$tmp/a_file"
rc=0
"$src/scripts/new_run_dir.sh" "$tmp/a_file/runs" cube > /dev/null 2>&1 || rc=$?
[ "$rc" -eq 3 ] || { echo "under a file: exit $rc, expected 3"; exit 1; }
echo "8 runs, 8 folders; under a file: exit 3"
