# Source this file (bash or zsh) to enter the fodiff environment:
#   source scripts/env.sh
# It activates .venv, overlays the colcon workspace, and keeps ROS discovery on this machine.
# Run scripts/setup.sh first (scripts/run_system.py and the test command do it for you).

if [ -n "${BASH_SOURCE[0]:-}" ]; then
  _fodiff_here="${BASH_SOURCE[0]}"
else
  _fodiff_here="${(%):-%x}"  # zsh
fi
_fodiff_root="$(cd "$(dirname "$_fodiff_here")/.." && pwd)"

# colcon's setup scripts read unset variables: relax `set -u` while sourcing them.
case $- in *u*) _fodiff_nounset=1; set +u ;; *) _fodiff_nounset= ;; esac

if [ ! -f "$_fodiff_root/.venv/bin/activate" ] || [ ! -f "$_fodiff_root/ros2_ws/install/setup.sh" ]; then
  echo "env.sh: fodiff is not set up yet; run $_fodiff_root/scripts/setup.sh" >&2
else
  # shellcheck disable=SC1091
  . "$_fodiff_root/.venv/bin/activate"
  # The venv is the ROS prefix of the PyPI wheels (share/, lib/): put it under the overlay.
  case ":${AMENT_PREFIX_PATH:-}:" in
    *":$VIRTUAL_ENV:"*) ;;
    *) export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}" ;;
  esac
  # The ROS wheels' .pth (ros_wheels_bootstrapper) re-executes every Python process once,
  # to start it again with the wheels' libraries on LD_LIBRARY_PATH, unless its guard
  # variable says that is done: put them there and set the guard, one interpreter start
  # (about 20 ms) less in every process, colcon's own set-up script among them.
  for _fodiff_libs in "$VIRTUAL_ENV/lib" "$VIRTUAL_ENV"/lib/python3*/site-packages/ros_*.libs; do
    case ":${LD_LIBRARY_PATH:-}:" in
      *":$_fodiff_libs:"*) ;;
      *) [ -d "$_fodiff_libs" ] && export LD_LIBRARY_PATH="$_fodiff_libs${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" ;;
    esac
  done
  unset _fodiff_libs
  export _ROS_WHEELS_BOOTSTRAP_COMPLETE=1
  COLCON_CURRENT_PREFIX="$_fodiff_root/ros2_ws/install"
  if [ -n "${ZSH_VERSION:-}" ]; then
    . "$_fodiff_root/ros2_ws/install/setup.zsh"
  else
    # shellcheck disable=SC1091
    . "$_fodiff_root/ros2_ws/install/setup.bash"
  fi
  unset COLCON_CURRENT_PREFIX
  export LD_LIBRARY_PATH="${LD_LIBRARY_PATH%:}"  # colcon's trailing ':' (this directory)
  export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
  export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
  # One BLAS thread per process: the matrices of a step are small, and the graph runs
  # several processes on few cores, where OpenBLAS's idle threads spin against the work
  # (the same numbers, bit for bit; docs/design-notes.md, "Core speed").
  export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
  export FODIFF_ROOT="$_fodiff_root"
fi
[ -n "$_fodiff_nounset" ] && set -u
unset _fodiff_here _fodiff_root _fodiff_nounset
