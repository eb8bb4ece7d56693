# Sourced by the end-to-end tests that run ./launch.sh to its end: what the run left, for the test's log.
# e2e_show_run DIR N: the run's summary.json and the last N lines of each process's log.
e2e_show_run() {
  echo "--- summary.json"; cat "$1/summary.json" 2>/dev/null || echo "(none)"
  for f in "$1"/*.log; do echo "--- $(basename "$f") (last lines)"; tail -n "$2" "$f"; done
}
