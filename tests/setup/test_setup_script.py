"""scripts/setup.sh stops a bad environment with a one-line reason, before any build."""

from __future__ import annotations

import os
import shutil
import subprocess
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


def test_setup_with_old_python_stops_with_one_line(tmp_path: Path) -> None:
    root = _fake_root(tmp_path)
    old_python = tmp_path / "python3.9"
    old_python.write_text('#!/bin/sh\nexec python3 -c "import sys; sys.exit(1)" "$@"\n')
    old_python.chmod(0o755)
    if shutil.which("cc") is None or shutil.which("c++") is None:
        pytest.skip("needs a compiler on PATH to reach the Python check")
    completed = _setup(
        root, _bin(tmp_path, "python3", "cmake", "cc", "c++"), FODIFF_PYTHON=str(old_python)
    )
    assert completed.returncode == 1
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1
    assert "is not CPython 3.10-3.13 with venv" in lines[0]
    assert not (root / ".venv").exists()
