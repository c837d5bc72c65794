"""Start-up of a headless run: what a whole ``run_system --headless`` process spends besides
its steps, part by part, side by side with another tree.

Run (inside the environment, ``source scripts/env.sh``)::

    python benchmarks/bench_startup.py                         # this checkout
    python benchmarks/bench_startup.py --against /tmp/base     # and a checkout of another commit
    python benchmarks/bench_startup.py --durations 0.2,6,24    # also longer runs

Each measurement is a fresh process running the tree's ``scripts/run_system.py`` (its
imports, then its ``main()``; its ``_bootstrap`` is left out, as it only checks that the
script runs inside the environment). Its CPU time is read at its first line ("interpreter":
Python, site and the .pth files, re-executions included, as Linux keeps a process's CPU time
across ``execve``), after the script's imports, around the construction of the step objects
the driver makes ("set-up": ``FieldStep``, ``CoordinatorStep``, ``ActuatorBatch``) and at
the end of ``main`` (the rest: parsing, the scenario, the steps, the table). "exit" is the
interpreter's shutdown: the whole process's user + system time, read by the parent, minus
the end of ``main``.

``--against`` measures the packages of another source tree (``git worktree add --detach
/tmp/base main``) in the environment that tree's ``scripts/env.sh`` would give: without the
ROS wheels' bootstrapper guard if that env.sh does not set it. Both trees' sources are
byte-compiled first (this machine sets ``PYTHONDONTWRITEBYTECODE``; ``scripts/setup.sh``
compiles a checkout's own). The trees run alternately ``--repeat`` times; the table shows
the best of each, CPU seconds. Compare the columns, not the numbers of two days.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
_PACKAGES = ("fodiff_core", "fodiff_ros", "fodiff_bringup")
_GUARD = "_ROS_WHEELS_BOOTSTRAP_COMPLETE"  # set: the ROS wheels' .pth does not re-execute
_MARK = "STARTUP "
_CHILD = f"""
import time
started = time.process_time()
import json, runpy, sys, types
sys.modules["_bootstrap"] = types.ModuleType("_bootstrap")  # inside the environment already
script = runpy.run_path(sys.argv[1], run_name="run_system")  # its imports, not its main()
imported = time.process_time()
from fodiff_core import driver
spent = [0.0]

def clocked(make):
    def timed(*args, **kwargs):
        start = time.process_time()
        try:
            return make(*args, **kwargs)
        finally:
            spent[0] += time.process_time() - start
    return timed

for name in ("FieldStep", "CoordinatorStep", "ActuatorBatch"):
    setattr(driver, name, clocked(getattr(driver, name)))
sys.argv = sys.argv[1:]
code = script["main"]()
ended = time.process_time()
print({_MARK!r} + json.dumps(
    {{"code": code, "started": started, "imported": imported, "set_up": spent[0], "ended": ended}}
))
"""
PARTS = ("interpreter", "imports", "set-up", "rest of main", "exit", "whole process")


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _environment(tree: Path | None) -> dict[str, str]:
    """This process's environment, as ``tree``'s env.sh would give it (None: this tree)."""
    env = dict(os.environ)
    if tree is not None:
        sources = [str(tree / "ros2_ws" / "src" / package) for package in _PACKAGES]
        env["PYTHONPATH"] = os.pathsep.join([*sources, env.get("PYTHONPATH", "")])
        if _GUARD not in (tree / "scripts" / "env.sh").read_text(encoding="utf-8"):
            env.pop(_GUARD, None)
    return env


def measure(tree: Path | None, duration: float) -> dict[str, float]:
    """The parts of one ``run_system --headless --duration`` process on ``tree``'s packages."""
    script = (tree or ROOT) / "scripts" / "run_system.py"
    before = _children_cpu()
    completed = subprocess.run(
        [sys.executable, "-c", _CHILD, str(script), "--headless", "--duration", str(duration)],
        env=_environment(tree),
        capture_output=True,
        text=True,
        check=True,
    )
    whole = _children_cpu() - before
    line = next(line for line in completed.stdout.splitlines() if line.startswith(_MARK))
    times = json.loads(line.removeprefix(_MARK))
    if times["code"] != 0:
        raise SystemExit(f"run_system exited with {times['code']}: {completed.stderr}")
    return {
        "interpreter": times["started"],
        "imports": times["imported"] - times["started"],
        "set-up": times["set_up"],
        "rest of main": times["ended"] - times["imported"] - times["set_up"],
        "exit": whole - times["ended"],
        "whole process": whole,
    }


def _table(durations: list[float], best: dict[tuple[int, float], dict[str, float]]) -> str:
    """Markdown rows: each part of each duration; with two trees, before, after and the ratio."""
    two = any(tree == 1 for tree, _ in best)
    after_tree = 1 if two else 0
    lines = (
        ["| run | part | before | after | before/after |", "|---|---|---|---|---|"]
        if two
        else ["| run | part | CPU |", "|---|---|---|"]
    )
    for duration in durations:
        for part in PARTS:
            name, after = f"--duration {duration:g}", best[(after_tree, duration)][part]
            if two:
                before = best[(0, duration)][part]
                ratio = f"{before / after:.2f}x" if after > 0.0 else ""
                lines.append(f"| {name} | {part} | {before:.3f} s | {after:.3f} s | {ratio} |")
            else:
                lines.append(f"| {name} | {part} | {after:.3f} s |")
    return "\n".join(lines)


def main() -> None:
    """Measure this tree (and ``--against`` another) alternately and print the table."""
    options = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    options.add_argument("--against", type=Path, help="source tree to measure as 'before'")
    options.add_argument("--repeat", type=int, default=5, help="rounds (default 5)")
    options.add_argument(
        "--durations", default="0.2", help="comma-separated run lengths, s (default 0.2)"
    )
    args = options.parse_args()
    durations = [float(each) for each in args.durations.split(",")]
    trees: list[Path | None] = [args.against, None] if args.against else [None]
    for tree in trees:
        sources = (tree or ROOT) / "ros2_ws" / "src"
        subprocess.run([sys.executable, "-m", "compileall", "-q", str(sources)], check=True)
    best: dict[tuple[int, float], dict[str, float]] = {}
    for _ in range(args.repeat):
        for index, tree in enumerate(trees):
            for duration in durations:
                parts = measure(tree, duration)
                mine = best.setdefault((index, duration), {})
                for part, value in parts.items():
                    mine[part] = min(mine.get(part, float("inf")), value)
    print(f"before: {args.against}, after: {ROOT}" if args.against else f"tree: {ROOT}")
    print(_table(durations, best))


if __name__ == "__main__":
    main()
