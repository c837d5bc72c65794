"""Node processes use fodiff's Fast DDS profile unless the user names one of their own."""

from __future__ import annotations

import os
import textwrap
from pathlib import Path

import pytest
from fodiff_ros.tuning import PROFILE, PROFILES_ENV, WORKING_DIRECTORY_PROFILE, use_fodiff_profile
from fodiff_testing.processes import run_python

pytestmark = pytest.mark.ros

# A publisher with a reliable, transient-local KEEP_LAST history (the lockstep's QoS) that
# writes past its depth, in a process whose Fast DDS reads the profile PROFILES_ENV names.
PUBLISH = textwrap.dedent(
    """
    import rclpy
    from rclpy.node import Node
    from fodiff_ros.qos import LOCKSTEP
    from std_msgs.msg import String

    with rclpy.init():
        node = Node("profile_probe")
        publisher = node.create_publisher(String, "profile_probe", LOCKSTEP)
        for _ in range(LOCKSTEP.depth + 10):
            publisher.publish(String(data="x"))
        node.destroy_node()
    print("published")
    """
)

# A node process run by fodiff_ros.runner reports the profile file its Fast DDS reads.
REPORT_PROFILE = textwrap.dedent(
    """
    import os, sys
    from fodiff_ros import runner
    from fodiff_ros.lockstep_node import LockstepNode

    class Reporting(LockstepNode):
        def __init__(self):
            super().__init__("reporting")
            print(os.environ.get("FASTDDS_DEFAULT_PROFILES_FILE", "<unset>"), flush=True)
            self.finish(0)

    sys.exit(runner.run_node(Reporting, []))
    """
)


def output_of(code: str, env: dict[str, str], cwd: Path | None = None) -> str:
    completed = run_python(code, env=env, cwd=cwd)
    assert completed.returncode == 0, completed.stdout + completed.stderr
    return completed.stdout + completed.stderr


def without_profile_variable() -> dict[str, str]:
    return {key: value for key, value in os.environ.items() if key != PROFILES_ENV}


def test_fast_dds_parses_fodiffs_profile_without_complaint() -> None:
    env = without_profile_variable() | {PROFILES_ENV: str(PROFILE)}
    output = output_of(PUBLISH, env)
    assert "published" in output
    assert "Error" not in output  # Fast DDS reports what it cannot parse as XMLPARSER Error


# Each writer setting of the profile, its value there, and a value Fast DDS cannot parse.
SETTINGS = [
    ("disable_heartbeat_piggyback", "true", "maybe"),
    ("nanosec", "100000000", "a tenth"),  # of heartbeat_period
]


@pytest.mark.parametrize(("setting", "value", "broken"), SETTINGS, ids=[s[0] for s in SETTINGS])
def test_fast_dds_reads_each_writer_setting_of_the_named_profile(
    tmp_path: Path, setting: str, value: str, broken: str
) -> None:
    # The same profile with one value spoilt: Fast DDS names that setting in its complaint,
    # so it loads the file the variable names and parses the setting in its writer profile
    # (the complaint-free parse of the test above is not the silence of an unread file).
    text = PROFILE.read_text()
    assert text.count(f"<{setting}>{value}</{setting}>") == 1
    spoilt = tmp_path / "spoilt.xml"
    spoilt.write_text(text.replace(f"<{setting}>{value}<", f"<{setting}>{broken}<"))
    output = output_of(PUBLISH, without_profile_variable() | {PROFILES_ENV: str(spoilt)})
    assert "published" in output
    assert f"<{setting}> getXML" in output
    assert "Error parsing publisher profile" in output
    assert f"Error parsing '{spoilt}'" in output


def test_a_node_process_names_fodiffs_profile(tmp_path: Path) -> None:
    output = output_of(REPORT_PROFILE, without_profile_variable(), cwd=tmp_path)
    # the same file, whichever of the workspace's paths to the package the process took
    assert Path(output.splitlines()[0]).resolve() == PROFILE.resolve()


def test_a_node_process_keeps_the_users_profile(tmp_path: Path) -> None:
    own = tmp_path / "own.xml"
    own.write_text(PROFILE.read_text())
    output = output_of(REPORT_PROFILE, without_profile_variable() | {PROFILES_ENV: str(own)})
    assert output.splitlines()[0] == str(own)


def test_the_users_profile_in_the_working_directory_wins(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / WORKING_DIRECTORY_PROFILE).write_text(PROFILE.read_text())
    monkeypatch.chdir(tmp_path)
    environ: dict[str, str] = {}
    assert not use_fodiff_profile(environ)
    assert environ == {}


def test_fodiffs_profile_is_named_when_there_is_none(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    environ: dict[str, str] = {}
    assert use_fodiff_profile(environ)
    assert environ == {PROFILES_ENV: str(PROFILE)}
