#!/usr/bin/env bash
# Set up fodiff on a machine that has Python 3.10-3.13 with venv, a C/C++ compiler and cmake:
# create .venv, install the pinned requirements (ROS 2 Kilted from PyPI wheels), build the
# colcon workspace, byte-compile its sources. Idempotent: a second run with nothing changed
# only checks stamps and bytecode.
#
# Usage: scripts/setup.sh [--force]      (--force rebuilds even when the stamps match)
# Environment: FODIFF_PYTHON=/path/to/python3 picks the interpreter for a new .venv.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
ws="$root/ros2_ws"
force=0
case "${1:-}" in
  --force) force=1 ;;
  -h|--help) sed -n '2,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
  "") ;;
  *) echo "setup: unknown argument '$1' (try --help)" >&2; exit 2 ;;
esac

fail() { echo "setup: $*" >&2; exit 1; }
say() { echo "setup: $*"; }

# --- the machine ----------------------------------------------------------------------------
# The ROS wheels' .pth starts every Python of the venv twice, to put their libraries on
# LD_LIBRARY_PATH, unless its guard is set: the checks and the byte-compiling load none.
no_ros_libs() { _ROS_WHEELS_BOOTSTRAP_COMPLETE=1 "$@"; }
python_ok() {  # the ROS 2 Kilted wheels exist for CPython 3.10 to 3.13
  no_ros_libs "$1" -c 'import sys, venv; sys.exit(0 if (3, 10) <= sys.version_info[:2] <= (3, 13) else 1)' \
    >/dev/null 2>&1
}
pick_python() {
  if [ -n "${FODIFF_PYTHON:-}" ]; then
    python_ok "$FODIFF_PYTHON" || fail "FODIFF_PYTHON=$FODIFF_PYTHON is not CPython 3.10-3.13 with venv"
    echo "$FODIFF_PYTHON"; return
  fi
  for candidate in python3.11 python3.12 python3.13 python3.10 python3; do
    if command -v "$candidate" >/dev/null 2>&1 && python_ok "$candidate"; then
      command -v "$candidate"; return
    fi
  done
  found="$(command -v python3 >/dev/null 2>&1 && python3 -V 2>&1 || echo none)"
  fail "needs CPython 3.10 to 3.13 with the venv module (found: $found); set FODIFF_PYTHON"
}
command -v cmake >/dev/null 2>&1 || fail "cmake not found: install cmake 3.16 or newer"
cmake_version="$(cmake --version | head -n1 | awk '{print $3}')"
if [ "$(printf '%s\n3.16\n' "$cmake_version" | sort -V | head -n1)" != "3.16" ]; then
  fail "cmake $cmake_version is too old: fodiff_msgs needs cmake 3.16 or newer"
fi
command -v "${CC:-cc}" >/dev/null 2>&1 || command -v gcc >/dev/null 2>&1 \
  || fail "no C compiler found (cc/gcc): install one, e.g. 'apt-get install build-essential'"
command -v "${CXX:-c++}" >/dev/null 2>&1 || command -v g++ >/dev/null 2>&1 \
  || fail "no C++ compiler found (c++/g++): install one, e.g. 'apt-get install g++'"

# --- the virtual environment ----------------------------------------------------------------
if [ ! -x "$venv/bin/python" ] || ! python_ok "$venv/bin/python"; then
  python="$(pick_python)"
  say "creating .venv with $("$python" -V 2>&1)"
  rm -rf "$venv"
  "$python" -m venv "$venv" || fail "'$python -m venv' failed (on Debian/Ubuntu: apt-get install python3-venv)"
fi
req_stamp="$venv/.fodiff-requirements.sha256"
req_hash="$(sha256sum "$root/requirements.txt" | cut -d' ' -f1)"
if [ "$force" = 1 ] || [ "$(cat "$req_stamp" 2>/dev/null)" != "$req_hash" ]; then
  say "installing pinned requirements into .venv (first time: about a minute)"
  log="$venv/pip-install.log"
  if ! "$venv/bin/python" -m pip install --disable-pip-version-check -q -r "$root/requirements.txt" \
      >"$log" 2>&1; then
    tail -n 5 "$log" >&2
    fail "pip could not install requirements.txt (full log: $log)"
  fi
  echo "$req_hash" > "$req_stamp"
fi

# --- the colcon workspace -------------------------------------------------------------------
build_stamp="$ws/install/.fodiff-build.sha256"
build_hash="$(cd "$ws/src" && find . -type f \( -name package.xml -o -name CMakeLists.txt \
  -o -name '*.cmake' -o -name '*.msg' -o -name setup.py -o -name setup.cfg -o -path '*/resource/*' \
  -o -path '*/config/*' \) -print0 | LC_ALL=C sort -z | xargs -0 sha256sum | sha256sum | cut -d' ' -f1)"
build_hash="$build_hash-$req_hash"
if [ "$force" = 1 ] || [ "$(cat "$build_stamp" 2>/dev/null)" != "$build_hash" ]; then
  say "building the workspace with colcon"
  log="$ws/colcon-build.log"
  if ! (
    cd "$ws"
    # shellcheck disable=SC1091
    source "$venv/bin/activate"
    export AMENT_PREFIX_PATH="$venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
    export CMAKE_PREFIX_PATH="$venv${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
    colcon build --symlink-install --event-handlers console_cohesion- \
      --cmake-args -DPython3_EXECUTABLE="$venv/bin/python" -DBUILD_TESTING=OFF
  ) >"$log" 2>&1; then
    grep -E "CMake Error|error:|Failed" "$log" | head -n 5 >&2 || tail -n 5 "$log" >&2
    fail "colcon build failed (full log: $log)"
  fi
  # A missing rosidl generator is skipped silently: check the Python bindings really exist.
  if ! ls "$ws"/install/fodiff_msgs/lib/python3*/site-packages/fodiff_msgs/msg/_field_state.py \
      >/dev/null 2>&1; then
    fail "fodiff_msgs built without Python bindings (rosidl_generator_py missing?), see $log"
  fi
  echo "$build_hash" > "$build_stamp"
fi
# --- bytecode ----------------------------------------------------------------------------
# As pip does for the wheels: with PYTHONDONTWRITEBYTECODE set (as on some machines) Python
# would compile fodiff's sources again in every process. Only new or changed files are
# compiled; a file changed later is compiled in memory until the next setup.
no_ros_libs "$venv/bin/python" -m compileall -q "$ws/src" "$ws/install" "$root/scripts" >&2 \
  || fail "python -m compileall found a source it cannot compile (listed above)"
say "ready: 'source scripts/env.sh' enters the environment"
