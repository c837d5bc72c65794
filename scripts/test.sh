#!/usr/bin/env bash
# The fodiff test command: set up if needed, then lint (ruff), type-check (mypy) and run the
# whole pytest suite. Extra arguments go to pytest (e.g. scripts/test.sh -k lockstep -x).
# Exits non-zero on any failure, including "no test ran".
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
cd "$root"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
echo "test: ruff"
ruff check .
echo "test: mypy"
mypy
echo "test: pytest"
status=0
python -m pytest "$@" || status=$?
if [ "$status" = 5 ]; then
  echo "test: pytest collected no test" >&2
  exit 1
fi
exit "$status"
