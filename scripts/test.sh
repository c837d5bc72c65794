#!/usr/bin/env bash
# The fodiff test command: set up if needed, then lint (ruff), type-check (mypy) and run the
# whole pytest suite, on two pytest-xdist workers (tests/conftest.py says which tests share
# one). Extra arguments go to pytest (e.g. scripts/test.sh -k lockstep -x; -n 0 runs the
# tests in this process, one after another). Ends with the number of skipped tests and why
# each was skipped. Exits non-zero on any failure, including "no test ran".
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
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
status=0
python -m pytest -n 2 --dist loadgroup --junitxml="$scratch/pytest.xml" "$@" || status=$?
python - "$scratch/pytest.xml" <<'EOF' || echo "test: could not read pytest's report" >&2
"""Print the skipped tests of pytest's JUnit XML report, and why each was skipped."""
import sys
from pathlib import Path
from xml.etree import ElementTree

report = Path(sys.argv[1])
if not report.is_file():
    print("test: pytest wrote no report: skips unknown")
    sys.exit(0)
skips = [
    (f"{case.get('classname')}.{case.get('name')}", skip.get("message", ""))
    for case in ElementTree.parse(report).iter("testcase")
    for skip in case.iter("skipped")
]
print(f"test: {len(skips)} skipped")
for name, reason in skips:
    print(f"test:   {name}: {reason}")
EOF
if [ "$status" = 5 ]; then
  echo "test: pytest collected no test" >&2
  exit 1
fi
exit "$status"
