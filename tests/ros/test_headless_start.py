"""run_system.py --headless starts without the libraries only the ROS layouts and tools use."""

from __future__ import annotations

import json

from fodiff_testing.processes import SCRIPTS, run_python

# Imported by the ROS layouts, the bag tools, the reports or rarely used core options (the
# sparse LU of Robin and Dirichlet walls); a headless run of a preset needs none of them
# (docs/design-notes.md, "Core speed").
NOT_FOR_HEADLESS = (
    "rclpy",
    "fodiff_msgs",
    "fodiff_bringup.launch",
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
import json, runpy, sys
sys.path.insert(0, {str(SCRIPTS)!r})
sys.argv = ["run_system.py", "--headless", "--duration", "0.04"]
try:
    runpy.run_path({str(SCRIPTS / "run_system.py")!r}, run_name="__main__")
except SystemExit as end:
    code = end.code
print("MODULES", json.dumps({{"code": code, "modules": sorted(sys.modules)}}))
"""


def test_a_headless_run_imports_no_ros_bag_plot_or_yaml_library() -> None:
    completed = run_python(RUN_AND_LIST_MODULES)
    assert completed.returncode == 0, completed.stderr
    line = next(line for line in completed.stdout.splitlines() if line.startswith("MODULES "))
    report = json.loads(line.removeprefix("MODULES "))
    assert report["code"] == 0
    modules = set(report["modules"])
    assert {"fodiff_core.driver", "fodiff_bringup.system", "scipy.linalg"} <= modules
    loaded = sorted(
        name
        for name in modules
        for banned in NOT_FOR_HEADLESS
        if name == banned or name.startswith(f"{banned}.")
    )
    assert loaded == []
