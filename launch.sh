#!/usr/bin/env bash
# Runs the stack: installs what is missing, builds incrementally, starts every process of the stack as a
# separate process on one LCM bus (and lcm-logger recording it), runs the task, and writes the results.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="${FG_BUILD_DIR:-$root/build}"
bin="$build/bin"

usage() {
  cat <<'USAGE'
Usage: ./launch.sh [options]

Runs the finger-gaiting stack (sim_driver, tracker_sim, planner, controller, lcm-logger) as separate
processes on one LCM bus. Default task: the lettered cube, face A to face B, in real time.

Task
  --object NAME        cube | sphere | truck | duck | bunny            (default cube)
  --start FACE|Q       start orientation: cube face A-F or w,x,y,z      (default A); it rests on a stand:
                       within 15 deg of a face down (cube) or upright (the others), any yaw
  --goal FACE|Q        goal orientation: cube face A-F or w,x,y,z       (default B); for the cube a
                       face down at any yaw (any other is refused, naming the nearest such goal)
  --sequence LIST      a sequence of faces, e.g. F,A,B,C,D,E,F (overrides --goal)
  --translate 0,DY,DZ  then translate by this from where the grasp left the object, m (y and z only;
                       the paper's Fig. 8: --goal B --translate 0,-0.018,0)
  --perturb SCHEDULE   perturbations: t:fx,fy,fz[,tx,ty,tz][:duration];...  (s, N, N m, s)
  --seed S             seed for the simulator's randomisation       (default 1)
Running
  --clock real|sim     real time (default) or lockstep simulated time (faster, deterministic)
  --driver sim|hw      simulated hand (default) or the Dynamixel driver (see docs/hw_driver.md)
  --port DEV           --driver hw on a real rig: the servos' serial port, e.g. /dev/ttyUSB0 (then neither
                       the simulator nor tracker_sim is started). Without it, hw_driver drives the
                       simulated hand's motors as XM430 servos on a pseudo-terminal
  --hw-config FILE     hw_driver configuration (default hw_driver/config/model_q.json with --port,
                       hw_driver/config/model_q_sim.json without)
  --gait FILE          JSON of gait parameters for the controller's mode library (keys: GaitConfig
                       fields, controller/modes/include/fg/modes/model_q_executor.hpp)
  --out DIR            output folder (default runs/<date>-<object>, -2, -3, ... if taken)
  --lcm-url URL        LCM bus (default: $LCM_DEFAULT_URL or udpm ttl=0 on this host)
  --duration S         stop after S seconds of wall time (default: until the task ends, 600 s cap)
  --no-build           skip the dependency check and build
  --trace-modes        log every decision of the mode library in controller.log (debugging)
  -h, --help           this text

Output: <out>/summary.json, <out>/run.lcmlog (replay: lcm-logplayer <out>/run.lcmlog), plots, frames,
and one log file per process. Ctrl-C stops every process cleanly and still writes the results.
Monitoring: scripts/lcm_spy.sh (lcm-spy with every project type).
USAGE
}

object=cube start=A goal=B sequence="" translate="" perturb="" seed=1 clock=real driver=sim port="" hw_config=""
out="" lcm_url="" duration="" do_build=1 gait="" trace_modes=0
need() { [ $# -ge 2 ] || { echo "launch.sh: $1 needs a value (see --help)" >&2; exit 2; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --object) need "$@"; object="$2"; shift 2 ;;
    --start) need "$@"; start="$2"; shift 2 ;;
    --goal) need "$@"; goal="$2"; shift 2 ;;
    --sequence) need "$@"; sequence="$2"; shift 2 ;;
    --translate) need "$@"; translate="$2"; shift 2 ;;
    --perturb) need "$@"; perturb="$2"; shift 2 ;;
    --seed) need "$@"; seed="$2"; shift 2 ;;
    --clock) need "$@"; clock="$2"; shift 2 ;;
    --driver) need "$@"; driver="$2"; shift 2 ;;
    --port) need "$@"; port="$2"; shift 2 ;;
    --hw-config) need "$@"; hw_config="$2"; shift 2 ;;
    --gait) need "$@"; gait="$2"; shift 2 ;;
    --out) need "$@"; out="$2"; shift 2 ;;
    --lcm-url) need "$@"; lcm_url="$2"; shift 2 ;;
    --duration) need "$@"; duration="$2"; shift 2 ;;
    --no-build) do_build=0; shift ;;
    --trace-modes) trace_modes=1; shift ;;
    *) echo "launch.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$object" in cube|sphere|truck|duck|bunny) ;; *) echo "launch.sh: unknown object '$object'" >&2; exit 2 ;; esac
case "$clock" in real|sim) ;; *) echo "launch.sh: --clock must be real or sim" >&2; exit 2 ;; esac
case "$driver" in sim|hw) ;; *) echo "launch.sh: --driver must be sim or hw" >&2; exit 2 ;; esac
[[ "$seed" =~ ^[0-9]{1,18}$ ]] || { echo "launch.sh: --seed must be a non-negative integer of at most 18 digits" >&2; exit 2; }
if [ -n "$duration" ] && ! [[ "$duration" =~ ^[0-9]+([.][0-9]+)?$ ]]; then
  echo "launch.sh: --duration must be a number of seconds" >&2; exit 2
fi
num='-?[0-9]+([.][0-9]+)?'
if [ -n "$translate" ] && ! [[ "$translate" =~ ^0+([.]0+)?,$num,$num$ ]]; then
  echo "launch.sh: --translate must be 0,dy,dz in metres (the Model Q translates in y and z only)" >&2; exit 2
fi
if [ -n "$gait" ]; then
  [ -f "$gait" ] || { echo "launch.sh: --gait: no such file '$gait'" >&2; exit 2; }
  gait="$(cd "$(dirname "$gait")" && pwd)/$(basename "$gait")"
fi
if [ "$driver" = hw ] && [ "$clock" = sim ]; then
  echo "launch.sh: --driver hw runs in real time only (--clock real)" >&2; exit 2
fi

if [ "$do_build" -eq 1 ]; then "$root/scripts/build.sh"; fi
"$root/scripts/net_setup.sh" || true

if [ -n "$out" ]; then
  mkdir -p "$out"
  out="$(cd "$out" && pwd)"
else
  out="$("$root/scripts/new_run_dir.sh" "$root/runs" "$object")" || exit 1
fi
# The results of an earlier run into the same folder go: score_run reads the controller's result and the
# launcher's record in the summary beside the log, and must not find a stale one.
rm -f "$out/summary.json" "$out/controller_result.json"
# The controller checks the task first (goals, gait, whether the object can be held at the goal and can
# rest at the start), so a task it would refuse is refused here, before anything starts. The refusal is
# still a result: summary.json says why.
task_args=(--goal "$goal")
[ -n "$sequence" ] && task_args=(--sequence "$sequence")
[ -n "$translate" ] && task_args+=(--translate "$translate")
[ -n "$gait" ] && task_args+=(--gait "$gait")
ctl_debug=()
[ "$trace_modes" = 1 ] && ctl_debug=(--trace_modes)
# The words of a process's ERROR lines on stdin, without the log prefix ("HH:MM:SS.mmm [name] ERROR: "), on one line.
error_words() { sed 's/^[0-9:.]* \[[A-Za-z0-9_]*\] ERROR: //' | tr '\n' ' ' | sed 's/ *$//'; }
# A run refused before anything starts is still a result: summary.json says why.
write_refusal() {  # reason
  esc() { printf '%s' "$1" | sed 's/\\/\\\\/g; s/"/\\"/g'; }
  printf '{\n  "success": false,\n  "reason": "%s",\n  "object": "%s",\n  "start": "%s",\n  "goal": "%s",\n  "seed": %s,\n  "n_actions": 0,\n  "drops": 0\n}\n' \
    "$(esc "$1")" "$(esc "$object")" "$(esc "$start")" "$(esc "${sequence:-$goal}")" "$seed" >"$out/summary.json"
  echo "[launch] summary ($out/summary.json) written" | sed "s|$root/||g"
}
if [ -x "$bin/controller" ] && ! check=$("$bin/controller" --check-task --object "$object" --start "$start" \
    "${task_args[@]}" 2>&1); then
  why=$(echo "$check" | error_words | sed 's/^bad task: //')
  echo "launch.sh: the controller refuses this task:" >&2
  echo "  $why" >&2
  write_refusal "task refused: $why"
  exit 2
fi
# A schedule fg_perturb would refuse once started (and the lockstep run would then wait for it).
if [ -n "$perturb" ] && [ -x "$bin/fg_perturb" ] && ! check=$("$bin/fg_perturb" --check --schedule "$perturb" 2>&1); then
  why=$(echo "$check" | error_words)
  echo "launch.sh: --perturb: $why" >&2
  write_refusal "task refused: --perturb: $why"
  exit 2
fi
[ -n "$lcm_url" ] || lcm_url="${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0}"
export LCM_DEFAULT_URL="$lcm_url"
# Two stacks on one bus hear each other's commands, status and poses, and both runs are spoiled without
# a word. A stack already live on this bus (any of its high-rate channels heard within half a second;
# a camera tracker's OBJECT_POSE alone is not one) is refused: give this run a bus of its own.
if [ -x "$bin/fg_bus_probe" ]; then
  # The probe is also the first to open the bus: a URL LCM cannot open is refused here, with its reason.
  if ! probe=$("$bin/fg_bus_probe" --lcm-url "$lcm_url" count --seconds 0.5 \
      --channel 'HAND_COMMAND|HAND_STATUS|SIM_TRUTH|SIM_CLOCK|CONTROLLER_STATUS' 2>&1); then
    why=$(echo "$probe" | grep -v '^received=' | error_words)
    echo "launch.sh: --lcm-url: $why" >&2
    write_refusal "bus unusable: $why"
    exit 2
  fi
  heard=$(echo "$probe" | sed -n 's/^received=//p')
  if [ "${heard:-0}" -gt 0 ] 2>/dev/null; then
    why="another stack is live on the LCM bus $lcm_url ($heard of its messages in 0.5 s); give this run its own bus, e.g. --lcm-url 'udpm://239.255.76.67:$((7668 + RANDOM % 200))?ttl=0', or stop the other"
    echo "launch.sh: $why" >&2
    write_refusal "bus busy: $why"
    exit 2
  fi
fi
echo "[launch] object=$object start=$start goal=${sequence:-$goal} clock=$clock driver=$driver seed=$seed"
echo "[launch] output: $out"
echo "[launch] bus: $lcm_url"

pids=()
names=()
# The camera preview renders a full frame; in lockstep nobody watches it live and it costs a fifth of
# the run's wall time, so it is off there (the frames folder still gets a picture every 5 s).
preview=()
[ "$clock" = sim ] && preview=(--preview-hz 0)
# Each process is told to stop (SIGTERM, which it handles as Ctrl-C) if launch.sh itself dies without
# stopping it (killed with SIGKILL, a crash): left running, a lockstep stack kept its bus busy for good,
# and on a real rig hw_driver would hold the servos with nothing commanding them. setpriv is util-linux's
# (essential in Debian).
pdeath=()
command -v setpriv >/dev/null 2>&1 && pdeath=(setpriv --pdeathsig TERM --)
start_proc() {  # name, then the command
  local name="$1"; shift
  "${pdeath[@]}" "$@" >"$out/$name.log" 2>&1 &
  pids+=($!)
  names+=("$name")
  echo "[launch] started $name (pid $!): $*" | sed "s|$root/||g"
}
stop_stage() {  # tenths of a second to wait, then the names of the processes to stop (SIGINT)
  local tenths="$1"; shift
  local stage=()
  for i in "${!pids[@]}"; do
    for n in "$@"; do
      if [ "${names[$i]}" = "$n" ]; then kill -INT "${pids[$i]}" 2>/dev/null || true; stage+=("${pids[$i]}"); fi
    done
  done
  local t=0
  while [ $t -lt "$tenths" ]; do
    local alive=0
    for p in "${stage[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.1 || true; t=$((t + 1))
  done
}
# In the order a rig is shut down: what commands the hand first, then the hand's driver (hw_driver turns
# the servos' torque off and confirms it, over the pseudo-terminal that sim_driver serves in the
# simulated --driver hw path: stopped together, sim_driver went first and nothing was confirmed), then
# everything left: the simulator and the logger (which records every last message), and any process not
# named above, so that each is asked to stop before the SIGKILL.
stop_all() {
  stop_stage 30 controller fg_perturb planner tracker_sim
  stop_stage 30 hw_driver
  stop_stage 50 "${names[@]}"
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
interrupted=0
trap 'interrupted=1' INT TERM

if command -v lcm-logger >/dev/null 2>&1; then
  start_proc lcm-logger lcm-logger --lcm-url="$lcm_url" --quiet --flush-interval=200 --force "$out/run.lcmlog"
else
  echo "[launch] WARNING: lcm-logger not found: this run is not recorded" >&2
fi

missing=()
# The planner answers within 1 ms at p99 only with real-time priority on a loaded machine (planner/README.md).
rt=()
[ "$(id -u)" -eq 0 ] && rt=(--rt_priority 50)
# In real time the loops that stand in for hardware and the control loop run SCHED_FIFO too (as on the
# real rig), so a busy machine (a build, a benchmark) does not make the tracker miss frames. Lockstep
# needs no priorities: nothing there runs against the wall clock.
sim_rt=() trk_rt=() ctl_rt=() pty_rt=()
if [ "$(id -u)" -eq 0 ] && [ "$clock" = real ]; then
  sim_rt=(--rt_priority 40) trk_rt=(--rt_priority 30) ctl_rt=(--rt_priority 45) pty_rt=(--rt-priority 20)
fi
[ -x "$bin/planner" ] && start_proc planner "$bin/planner" --lcm-url "$lcm_url" "${rt[@]}" || missing+=(planner)
if [ "$driver" = sim ]; then
  participants=()
  if [ "$clock" = sim ]; then
    participants=(--participants "tracker_sim,controller${perturb:+,tool}")
  fi
  [ -x "$bin/sim_driver" ] && start_proc sim_driver "$bin/sim_driver" --lcm-url "$lcm_url" --clock "$clock" \
    --object "$object" --start "$start" --seed "$seed" --pedestal_delay 0.9 "${participants[@]}" "${sim_rt[@]}" \
    || missing+=(sim_driver)
  if [ -n "$perturb" ]; then
    [ -x "$bin/fg_perturb" ] && start_proc fg_perturb "$bin/fg_perturb" --lcm-url "$lcm_url" --clock "$clock" \
      --schedule "$perturb" || missing+=(fg_perturb)
  fi
  [ -x "$bin/tracker_sim" ] && start_proc tracker_sim "$bin/tracker_sim" --lcm-url "$lcm_url" --clock "$clock" \
    --object "$object" --start "$start" --seed "$seed" --frames-dir "$out/frames" --frame-every 300 "${preview[@]}" \
    "${trk_rt[@]}" || missing+=(tracker_sim)
elif [ -n "$port" ]; then
  # A real rig: the servos are on $port and a camera tracker (not started here) publishes OBJECT_POSE.
  # The bus loop meets its 5 ms cycle on a loaded machine only with real-time priority (docs/hw_driver.md).
  hw_rt=()
  [ "$(id -u)" -eq 0 ] && hw_rt=(--rt-priority 20)
  [ -x "$bin/hw_driver" ] && start_proc hw_driver "$bin/hw_driver" --lcm-url "$lcm_url" --port "$port" \
    --config "${hw_config:-$root/hw_driver/config/model_q.json}" "${hw_rt[@]}" || missing+=(hw_driver)
  echo "[launch] real rig on $port: no simulator and no tracker_sim; start the camera tracker (OBJECT_POSE)"
else
  # No hardware: sim_driver presents the MuJoCo hand's motors as XM430 servos on a pseudo-terminal
  # (symlink in the output folder) and hw_driver drives them through the real protocol path; both read
  # the same configuration, so servo IDs, offsets and directions agree.
  hw_config="${hw_config:-$root/hw_driver/config/model_q_sim.json}"
  servo_link="$out/servo_bus"
  if [ -L "$servo_link" ]; then rm -f "$servo_link"; fi  # from an earlier run into the same folder
  if [ -x "$bin/sim_driver" ] && [ -x "$bin/hw_driver" ]; then
    start_proc sim_driver "$bin/sim_driver" --lcm-url "$lcm_url" --clock real --object "$object" \
      --start "$start" --seed "$seed" --pedestal_delay 0.9 --servo-bus pty --servo-link "$servo_link" \
      --servo-config "$hw_config" "${sim_rt[@]}"
    sim_pid="${pids[-1]}"
    for _ in $(seq 300); do
      { [ -e "$servo_link" ] || ! kill -0 "$sim_pid" 2>/dev/null; } && break
      sleep 0.1
    done
    if [ -e "$servo_link" ]; then
      start_proc hw_driver "$bin/hw_driver" --lcm-url "$lcm_url" --port "$servo_link" --config "$hw_config" \
        "${pty_rt[@]}"
    else
      echo "[launch] sim_driver made no servo bus (see $out/sim_driver.log)" >&2
      missing+=(hw_driver)
    fi
  else
    missing+=(sim_driver/hw_driver)
  fi
  if [ -n "$perturb" ]; then
    [ -x "$bin/fg_perturb" ] && start_proc fg_perturb "$bin/fg_perturb" --lcm-url "$lcm_url" --clock "$clock" \
      --schedule "$perturb" || missing+=(fg_perturb)
  fi
  [ -x "$bin/tracker_sim" ] && start_proc tracker_sim "$bin/tracker_sim" --lcm-url "$lcm_url" --clock "$clock" \
    --object "$object" --start "$start" --seed "$seed" --frames-dir "$out/frames" --frame-every 300 "${preview[@]}" \
    "${trk_rt[@]}" || missing+=(tracker_sim)
fi
controller_pid=""
if [ -x "$bin/controller" ]; then
  start_proc controller "$bin/controller" --lcm-url "$lcm_url" --clock "$clock" --object "$object" \
    --start "$start" "${task_args[@]}" --seed "$seed" --out "$out" "${ctl_rt[@]}" "${ctl_debug[@]+"${ctl_debug[@]}"}"
  controller_pid="${pids[-1]}"
else
  missing+=(controller)
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "[launch] not built yet, so not running: ${missing[*]}"
fi

# A process that exits while the controller still runs is said at once, with its exit code: in lockstep
# the run would otherwise only wait for it and end, 10 s later, as a silent clock. fg_perturb exits by
# design after its last pulse (code 0).
reported=" "
exits=()  # NAME:CODE:first ERROR line of its log, for the summary
report_exits() {
  local i p n rc err
  for i in "${!pids[@]}"; do
    p="${pids[$i]}"; n="${names[$i]}"
    [ "$p" = "$controller_pid" ] && continue
    [[ "$reported" == *" $n "* ]] && continue
    kill -0 "$p" 2>/dev/null && continue
    rc=0; wait "$p" 2>/dev/null || rc=$?
    reported="$reported$n "
    [ "$n" = fg_perturb ] && [ $rc -eq 0 ] && continue
    err=$(grep -a -m 1 ' ERROR: ' "$out/$n.log" 2>/dev/null | error_words | cut -c 1-240 || true)
    echo "[launch] WARNING: $n exited (code $rc) while the controller runs${err:+: $err}; see $out/$n.log" |
      sed "s|$root/||g" >&2
    exits+=("$n:$rc:$err")
  done
}
limit="${duration:-600}"
stopped_by=""
t0=$(date +%s.%N)
# A Ctrl-C at a terminal reaches every process of the group: this loop's own sleep, date and grep die of it
# too, and under errexit that would end the script before the results are written. The loop only watches.
set +e
while [ $interrupted -eq 0 ]; do
  report_exits
  now=$(date +%s.%N)
  if awk -v a="$now" -v b="$t0" -v l="$limit" 'BEGIN{exit !(a-b>=l)}'; then
    echo "[launch] time limit of ${limit} s reached"
    if [ -n "$duration" ]; then stopped_by="its --duration limit of ${limit} s"; else stopped_by="its ${limit} s cap on a run"; fi
    break
  fi
  if [ -n "$controller_pid" ] && ! kill -0 "$controller_pid" 2>/dev/null; then
    echo "[launch] controller finished"; break
  fi
  if [ -z "$controller_pid" ] && [ -z "$duration" ]; then
    echo "[launch] no controller in this build: running the other processes for 10 s"
    limit=10; duration=10
  fi
  # Progress: the controller prints one progress line per second to its log; show the newest.
  if [ -n "$controller_pid" ] && [ -f "$out/controller.log" ]; then
    line=$(grep -a 'progress' "$out/controller.log" | tail -n 1 || true)
    [ -n "$line" ] && echo "[launch] ${line#*progress }"
  fi
  sleep 1
done
set -e
[ $interrupted -eq 1 ] && echo "[launch] interrupted: stopping every process"
stop_all

for i in "${!names[@]}"; do
  echo "[launch] ${names[$i]} log: $out/${names[$i]}.log" | sed "s|$root/||g"
done
exit_flags=()
for e in "${exits[@]}"; do exit_flags+=(--exited "$e"); done
stop_flags=()
[ -n "$stopped_by" ] && stop_flags=(--stopped-by "$stopped_by")
goal_flags=(--goal "$goal")
[ -n "$sequence" ] && goal_flags=(--sequence "$sequence")
[ -n "$translate" ] && goal_flags+=(--translate "$translate")
if [ -x "$bin/score_run" ] && [ -f "$out/run.lcmlog" ]; then
  echo "[launch] scoring the run from its log (simulator truth)"
  "$bin/score_run" --log "$out/run.lcmlog" --out "$out" --result "$out/controller_result.json" \
    --object "$object" --start "$start" "${goal_flags[@]}" "${exit_flags[@]}" "${stop_flags[@]+"${stop_flags[@]}"}" \
    >"$out/score_run.log" 2>&1 || true
  tail -n 1 "$out/score_run.log" | sed 's/^/[launch] /'
fi
if [ -x "$bin/render_run" ] && [ -f "$out/run.lcmlog" ]; then
  # Pictures of the hand in motion from the log (MuJoCo's renderer, offscreen); never fails the run.
  if "$bin/render_run" --log "$out/run.lcmlog" --out "$out/render" --every-s 2 >"$out/render_run.log" 2>&1; then
    echo "[launch] the hand in motion: $out/render/hand_sheet.png ($(tail -n 1 "$out/render_run.log" | cut -d' ' -f1))" | sed "s|$root/||g"
  else
    echo "[launch] could not render the hand ($out/render_run.log); the results above stand" | sed "s|$root/||g"
  fi
fi
if [ -f "$out/summary.json" ]; then
  echo "[launch] summary ($out/summary.json):"
  cat "$out/summary.json"
  if grep -q '"success": *true' "$out/summary.json"; then exit 0; fi
  exit 1
fi
echo "[launch] no summary.json was written: see the controller's log ($out/controller.log)"
[ ${#missing[@]} -eq 0 ] || exit 0
exit 1
