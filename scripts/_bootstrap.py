"""Make an entry script run inside the fodiff environment, from any directory.

Imported first by every ``scripts/*.py``: if the interpreter is not the project's ``.venv``
with the workspace overlay, run ``scripts/setup.sh`` (idempotent, seconds when nothing
changed) and re-execute the script under ``scripts/env.sh``. ``--help`` works either way.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _inside_environment() -> bool:
    return (
        Path(sys.prefix).resolve() == (ROOT / ".venv").resolve()
        and os.environ.get("FODIFF_ROOT") == str(ROOT)
    )


def ensure_environment() -> None:
    """Re-execute the calling script inside the set-up environment unless already there."""
    if _inside_environment():
        return
    import shlex  # noqa: PLC0415 (only to re-execute: the run inside needs neither)
    import subprocess  # noqa: PLC0415

    if subprocess.run(["bash", str(ROOT / "scripts" / "setup.sh")], check=False).returncode:
        sys.exit("fodiff set-up failed; see the message above")
    script = Path(sys.argv[0]).resolve()
    command = " ".join(
        ["source", shlex.quote(str(ROOT / "scripts" / "env.sh")), "&&", "exec", "python"]
        + [shlex.quote(str(script))]
        + [shlex.quote(arg) for arg in sys.argv[1:]]
    )
    os.execvp("bash", ["bash", "-c", command])


ensure_environment()
