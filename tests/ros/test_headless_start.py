"""run_system.py --headless starts without the libraries only the ROS layouts and tools use."""

from __future__ import annotations

import json
from typing import Any

from fodiff_testing.processes import SCRIPTS, run_python

# Imported by the ROS layouts, the bag tools, the reports or rarely used core options (the
# sparse LU of Robin and Dirichlet walls); a headless run of a preset needs none of them
# (docs/design-notes.md, "Core speed").
NOT_FOR_HEADLESS = (
    "rclpy",
    "fodiff_msgs",
    "fodiff_bringup.launch",
    "foxglove",
    "rosbags",
    "mcap",
    "matplotlib",
    "yaml",
    "scipy.interpolate",
    "scipy.optimize",
    "scipy.signal",
    "scipy.sparse.linalg",
)

RUN_AND_LIST_MODULES = f"""
import gc, json, runpy, sys
sys.path.insert(0, {str(SCRIPTS)!r})
sys.argv = ["run_system.py", "--headless", "--duration", "0.04"]
try:
    runpy.run_path({str(SCRIPTS / "run_system.py")!r}, run_name="__main__")
except SystemExit as end:
    code = end.code
report = {{"code": code, "modules": sorted(sys.modules), "collecting": gc.isenabled()}}
print("MODULES", json.dumps({{**report, "frozen": gc.get_freeze_count()}}))
"""


def _run_and_report() -> dict[str, Any]:
    completed = run_python(RUN_AND_LIST_MODULES)
    assert completed.returncode == 0, completed.stderr
    line = next(line for line in completed.stdout.splitlines() if line.startswith("MODULES "))
    report: dict[str, Any] = json.loads(line.removeprefix("MODULES "))
    assert report["code"] == 0
    return report


def test_a_headless_run_imports_no_ros_bag_plot_or_yaml_library() -> None:
    report = _run_and_report()
    modules = set(report["modules"])
    assert {"fodiff_core.driver", "fodiff_bringup.system", "scipy.linalg"} <= modules
    loaded = sorted(
        name
        for name in modules
        for banned in NOT_FOR_HEADLESS
        if name == banned or name.startswith(f"{banned}.")
    )
    assert loaded == []


def test_run_system_collects_garbage_again_after_its_imports_and_froze_them() -> None:
    # imported with the collector off, then frozen: the collector must be back on for the run
    report = _run_and_report()
    assert report["collecting"] is True
    assert report["frozen"] > 10_000  # the modules' objects (some 100,000)
