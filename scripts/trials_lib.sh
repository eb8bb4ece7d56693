# Sourced by the scripts that run a task as several trials (fig8.sh, fig11.sh); not run on its own.
#
# trials_check_rest NAME WHY ARG...: refuses (exit 2) the launch.sh options the script sets per trial.
# trials_prepare NAME OUT ARG...: makes OUT, sets clock (--clock sim unless ARG has --clock) and builds
# once unless ARG has --no-build; Ctrl-C then only sets interrupted=1 (the trial running writes its
# results, and the script tabulates the trials run).

trials_check_rest() {
  local name=$1 why=$2 a
  shift 2
  for a in "$@"; do
    case "$a" in
      --object|--goal|--start|--sequence|--seed|--out|--translate|--position)
        echo "$name: $a $why" >&2; exit 2 ;;
    esac
  done
}

trials_prepare() {
  local name=$1 dir=$2 a do_build=1
  shift 2
  mkdir -p "$dir" || { echo "$name: cannot create $dir" >&2; exit 2; }
  clock=(--clock sim)
  for a in "$@"; do
    [ "$a" = "--clock" ] && clock=()
    [ "$a" = "--no-build" ] && do_build=0
  done
  if [ $do_build -eq 1 ]; then
    echo "[${name%.sh}] installing what is missing and building, once"
    "$here/scripts/build.sh" || { echo "$name: the build failed" >&2; exit 1; }
  fi
  interrupted=0
  trap 'interrupted=1' INT TERM
}
