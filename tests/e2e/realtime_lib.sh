# Sourced by the real-time end-to-end tests: starts ./launch.sh (default task, real time) on a bus of the
# test's own and waits until the controller works on its goal. Sets out, url and launch (the pid); $1 and
# $2 are the source and build folders, $3 the multicast group's last byte (one per test).
e2e_start_realtime() {
  local root="$1" build="$2" group="$3"
  out=$(mktemp -d)
  local port=$((30000 + ($$ * 7) % 20000))
  url="udpm://239.255.76.$group:$port?ttl=0"  # processes are found by it up to the "?" (pgrep -f is a regex)
  export FG_BUILD_DIR="$build"
  "$root/launch.sh" --no-build --clock real --duration 90 --out "$out" --lcm-url "$url" >"$out/launch.out" 2>&1 &
  launch=$!
  for _ in $(seq 1 300); do
    grep -q "goal 1/1" "$out/controller.log" 2>/dev/null && return 0
    sleep 0.1
  done
  echo "the controller never started its goal"
  cat "$out"/*.log
  kill "$launch"
  exit 1
}
