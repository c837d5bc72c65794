"""scripts/setup.sh stops a bad environment with a one-line reason, before any build."""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TOOLS = ("bash", "env", "sort", "head", "awk", "cat", "dirname", "sha256sum", "cut", "sed", "rm")


def _fake_root(tmp_path: Path) -> Path:
    """A checkout with only setup.sh and requirements.txt: no .venv, no build."""
    root = tmp_path / "checkout"
    (root / "scripts").mkdir(parents=True)
    shutil.copy(ROOT / "scripts" / "setup.sh", root / "scripts" / "setup.sh")
    shutil.copy(ROOT / "requirements.txt", root / "requirements.txt")
    return root


def _bin(tmp_path: Path, *extra: str) -> Path:
    """A PATH folder with the basic tools and ``extra`` ones, nothing else."""
    folder = tmp_path / "bin"
    folder.mkdir()
    for tool in (*TOOLS, *extra):
        found = shutil.which(tool)
        assert found, tool
        (folder / tool).symlink_to(found)
    return folder


def _setup(root: Path, path: Path, **env: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(path / "bash"), str(root / "scripts" / "setup.sh")],
        capture_output=True,
        text=True,
        timeout=60,
        env={"PATH": str(path), "HOME": os.environ.get("HOME", "/root"), **env},
        check=False,
    )


def test_setup_without_cmake_stops_with_one_line(tmp_path: Path) -> None:
    root = _fake_root(tmp_path)
    completed = _setup(root, _bin(tmp_path, "python3", "cc", "c++"))
    assert completed.returncode == 1
    assert completed.stderr.strip().splitlines() == [
        "setup: cmake not found: install cmake 3.16 or newer"
    ]
    assert not (root / ".venv").exists()


def test_setup_without_compiler_stops_with_one_line(tmp_path: Path) -> None:
    root = _fake_root(tmp_path)
    completed = _setup(root, _bin(tmp_path, "python3", "cmake"))
    assert completed.returncode == 1
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1
    assert "no C compiler found" in lines[0]


# A python3 that answers as CPython VERSION would: the real interpreter with its
# version_info replaced for ``-c`` code, VERSION for ``-V``; anything else (such as
# ``-m venv``) fails with a line saying so.
FAKE_PYTHON = """#!/bin/sh
case "$1" in
  -V) echo "Python {version}" ;;
  -c) shift; code="$1"; shift
      exec {real} -c "import sys
sys.version_info = ({major}, {minor}, 0, 'final', 0)
$code" "$@" ;;
  *) echo "fake python {version}: $*" >&2; exit 3 ;;
esac
"""


def _fake_python(folder: Path, version: str) -> Path:
    major, minor = version.split(".")
    folder.mkdir(exist_ok=True)
    python = folder / "python3"
    python.write_text(
        FAKE_PYTHON.format(version=f"{version}.0", real=sys.executable, major=major, minor=minor)
    )
    python.chmod(0o755)
    return python


def _fake_build_tools(folder: Path) -> Path:
    """cmake 3.28 and C/C++ compilers that only need to be found."""
    folder.mkdir(exist_ok=True)
    for tool, script in {
        "cmake": 'echo "cmake version 3.28.3"',
        "cc": "exit 0",
        "c++": "exit 0",
    }.items():
        (folder / tool).write_text(f"#!/bin/sh\n{script}\n")
        (folder / tool).chmod(0o755)
    return folder


@pytest.mark.parametrize("version", ["3.9", "3.14"])
def test_setup_with_python_outside_3_10_to_3_13_stops_with_one_line(
    tmp_path: Path, version: str
) -> None:
    root = _fake_root(tmp_path)
    path = _fake_build_tools(_bin(tmp_path))
    _fake_python(path, version)  # the only python3 on PATH
    completed = _setup(root, path)
    assert completed.returncode == 1
    assert completed.stderr.strip().splitlines() == [
        f"setup: needs CPython 3.10 to 3.13 with the venv module (found: Python {version}.0); "
        "set FODIFF_PYTHON"
    ]
    assert not (root / ".venv").exists()


@pytest.mark.parametrize("version", ["3.9", "3.14"])
def test_setup_refuses_fodiff_python_outside_3_10_to_3_13(tmp_path: Path, version: str) -> None:
    root = _fake_root(tmp_path)
    python = _fake_python(tmp_path / "other", version)
    completed = _setup(root, _fake_build_tools(_bin(tmp_path)), FODIFF_PYTHON=str(python))
    assert completed.returncode == 1
    assert completed.stderr.strip().splitlines() == [
        f"setup: FODIFF_PYTHON={python} is not CPython 3.10-3.13 with venv"
    ]
    assert not (root / ".venv").exists()


@pytest.mark.parametrize("version", ["3.10", "3.13"])
def test_setup_takes_python_3_10_to_3_13(tmp_path: Path, version: str) -> None:
    # the same fake, in range, passes the check and is asked for the venv (which it fails)
    root = _fake_root(tmp_path)
    path = _fake_build_tools(_bin(tmp_path))
    python = _fake_python(path, version)
    completed = _setup(root, path)
    assert completed.returncode == 1
    assert completed.stdout.splitlines() == [f"setup: creating .venv with Python {version}.0"]
    assert f"fake python {version}.0: -m venv {root / '.venv'}" in completed.stderr
    assert f"setup: '{python} -m venv' failed" in completed.stderr


# A prepared .venv whose pip and colcon only log their calls (colcon "builds" the one file
# setup.sh looks for), so the stamps' logic runs in a second instead of a real build.
VENV_PYTHON = """#!/bin/sh
case "$1" in
  -m) echo "$2 $3" >> "{log}" ;;
  *) exec {real} "$@" ;;
esac
"""
COLCON = """#!/bin/sh
echo "colcon $1" >> "{log}"
mkdir -p install/fodiff_msgs/lib/python3.11/site-packages/fodiff_msgs/msg
touch install/fodiff_msgs/lib/python3.11/site-packages/fodiff_msgs/msg/_field_state.py
"""


def _prepared_checkout(tmp_path: Path) -> tuple[Path, Path]:
    """A checkout with a logging .venv and one message package; (root, the tools' log)."""
    root = _fake_root(tmp_path)
    log = tmp_path / "calls.log"
    log.touch()
    bin_folder = root / ".venv" / "bin"
    bin_folder.mkdir(parents=True)
    for name, text in {"python": VENV_PYTHON, "colcon": COLCON}.items():
        (bin_folder / name).write_text(text.format(log=log, real=sys.executable))
        (bin_folder / name).chmod(0o755)
    (bin_folder / "activate").write_text(f'PATH="{bin_folder}:$PATH"\n')
    package = root / "ros2_ws" / "src" / "fodiff_msgs"
    (package / "msg").mkdir(parents=True)
    (package / "package.xml").write_text("<package/>\n")
    (package / "msg" / "FieldState.msg").write_text("float64 amount\n")
    return root, log


def _setup_prepared(root: Path, *args: str) -> subprocess.CompletedProcess[str]:
    path = _fake_build_tools(root.parent / "tools")
    return subprocess.run(
        ["bash", str(root / "scripts" / "setup.sh"), *args],
        capture_output=True,
        text=True,
        timeout=60,
        env={"PATH": f"{path}:{os.environ['PATH']}", "HOME": os.environ.get("HOME", "/root")},
        check=False,
    )


READY = "setup: ready: 'source scripts/env.sh' enters the environment"
INSTALLING = "setup: installing pinned requirements into .venv (first time: about a minute)"
BUILDING = "setup: building the workspace with colcon"


COMPILE = "compileall -q"  # the byte-compiling of the sources, every run (changed files only)


def _calls(log: Path) -> list[str]:
    """The tools called since the last look (``pip install``, ``colcon build``, compileall)."""
    calls = log.read_text().splitlines()
    log.write_text("")
    return calls


def test_setup_a_second_time_changes_nothing_and_says_it_is_ready(tmp_path: Path) -> None:
    root, log = _prepared_checkout(tmp_path)
    first = _setup_prepared(root)
    assert first.returncode == 0, first.stderr
    assert first.stdout.splitlines() == [INSTALLING, BUILDING, READY]
    assert _calls(log) == ["pip install", "colcon build", COMPILE]
    stamps = {path: path.stat().st_mtime_ns for path in root.rglob("*.sha256")}
    assert len(stamps) == 2  # the requirements' and the build's
    second = _setup_prepared(root)
    assert second.returncode == 0, second.stderr
    assert second.stdout.splitlines() == [READY]
    assert second.stderr == ""
    assert _calls(log) == [COMPILE]  # no pip, no colcon
    assert {path: path.stat().st_mtime_ns for path in root.rglob("*.sha256")} == stamps


def test_setup_force_installs_and_builds_again(tmp_path: Path) -> None:
    root, log = _prepared_checkout(tmp_path)
    assert _setup_prepared(root).returncode == 0
    _calls(log)
    forced = _setup_prepared(root, "--force")
    assert forced.returncode == 0, forced.stderr
    assert forced.stdout.splitlines() == [INSTALLING, BUILDING, READY]
    assert _calls(log) == ["pip install", "colcon build", COMPILE]


def test_setup_builds_again_when_a_message_changes(tmp_path: Path) -> None:
    root, log = _prepared_checkout(tmp_path)
    assert _setup_prepared(root).returncode == 0
    _calls(log)
    (root / "ros2_ws" / "src" / "fodiff_msgs" / "msg" / "FieldState.msg").write_text(
        "float64 amount\nfloat64 peak\n"
    )
    rebuilt = _setup_prepared(root)
    assert rebuilt.returncode == 0, rebuilt.stderr
    assert rebuilt.stdout.splitlines() == [BUILDING, READY]
    assert _calls(log) == ["colcon build", COMPILE]


def test_setup_of_this_checkout_a_second_time_only_checks() -> None:
    # scripts/test.sh ran setup.sh before the tests: running it again finds nothing to do
    stamps = sorted(ROOT.glob(".venv/.fodiff-*.sha256")) + sorted(
        ROOT.glob("ros2_ws/install/.fodiff-*.sha256")
    )
    before = {path: path.stat().st_mtime_ns for path in stamps}
    completed = subprocess.run(
        ["bash", str(ROOT / "scripts" / "setup.sh")],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.splitlines() == [READY]
    assert len(before) == 2
    assert {path: path.stat().st_mtime_ns for path in stamps} == before
    # and fodiff's sources are byte-compiled, for processes that may not write bytecode
    driver = ROOT / "ros2_ws" / "src" / "fodiff_core" / "fodiff_core" / "driver.py"
    assert Path(importlib.util.cache_from_source(str(driver))).is_file()
