"""scripts/env.sh starts every Python process once, with the ROS wheels' libraries found."""

from __future__ import annotations

import os
import shlex
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ENV_SH = ROOT / "scripts" / "env.sh"

# The paths the ROS wheels' bootstrapper would put on LD_LIBRARY_PATH for an empty one.
BOOTSTRAPPER_PATHS = """
import os, ros_wheels_bootstrapper
have = {os.path.realpath(p) for p in os.environ["LD_LIBRARY_PATH"].split(os.pathsep)}
os.environ["LD_LIBRARY_PATH"] = ""
want = {os.path.realpath(p) for p in ros_wheels_bootstrapper.get_ros_paths().split(os.pathsep)}
print("MISSING", sorted(want - have))
"""


def _python_in_env(code: str, *options: str) -> subprocess.CompletedProcess[str]:
    """``python options -c code`` in a shell that sourced env.sh, from an environment
    without the bootstrapper's variables."""
    env = {
        name: value
        for name, value in os.environ.items()
        if name not in ("LD_LIBRARY_PATH", "_ROS_WHEELS_BOOTSTRAP_COMPLETE")
    }
    command = shlex.join(["python", *options, "-c", code])
    return subprocess.run(
        ["bash", "-c", f"source {shlex.quote(str(ENV_SH))} && {command}"],
        capture_output=True,
        text=True,
        timeout=60,
        env=env,
        check=False,
    )


def test_a_python_process_in_the_environment_starts_once_and_imports_rclpy() -> None:
    completed = _python_in_env("import rclpy", "-X", "importtime")
    assert completed.returncode == 0, completed.stderr
    # -X importtime reports `encodings` (imported before the .pth files run) once per start
    starts = [line for line in completed.stderr.splitlines() if line.endswith("| encodings")]
    assert len(starts) == 1, completed.stderr


def test_the_environment_has_every_library_path_of_the_ros_wheels_bootstrapper() -> None:
    completed = _python_in_env(BOOTSTRAPPER_PATHS)
    assert completed.returncode == 0, completed.stderr
    assert "MISSING []" in completed.stdout.splitlines(), completed.stdout
