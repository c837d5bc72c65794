"""Sweep speed: a 16-point sweep as ``scripts/sweep.py`` runs it against the same points run
one after another in one process, side by side (target: at least 1.8x on 2 cores).

Run: python benchmarks/bench_sweep.py [--duration 6] [--workers N] [--rounds 1]

The points are the static scenario with spray.gamma 0.3..1.0 (8 values) x spray.hir 10, 15,
each the paper's full 6 s by default. Every run is a fresh process, as a user's command is,
and times the same region on both sides: from the command line parsed into points
(``sweep_cli.plan``) to the files written (a JSON file per point, results.csv, summary.csv,
amount.png, by ``sweep_cli.write_outputs``); the process's imports are left out on both.

- ``sweep``: what ``sweep.py`` does, with its progress bar: a LocalCluster started (its
  workers forked from the process, which runs one thread then), ``run_sweep``, the cluster
  stopped. Phases: ``start`` until the last worker registered (the points are sent once
  every worker runs), ``points`` until the last point is stored.
- ``sweep, fork server``: the same from a process that runs a thread, so Dask's nanny starts
  the workers from its fork server (with the experiments' modules preloaded), as before.
- ``fork pool``: the same points on a ``multiprocessing`` pool of as many processes forked
  from this one, no Dask (each document back through the pool's pipe, stored as it comes):
  a reference for what Dask's scheduler, client and workers cost, not a way fodiff runs.
- ``loop``: ``runner.run_point`` then ``SweepStore.write`` for each point in turn, in one
  process whose BLAS runs one thread, as the sweep's workers' does: the same computation on
  one core.
- ``loop, BLAS threads``: the same loop with the BLAS's default threads, as a user's plain
  loop would run (shown for reference; see benchmarks/README.md).

CPU is the process's (all its threads) and its children's (the workers and their keepers,
waited for when the cluster stops). After one untimed sweep run (:data:`WARM_UP`) the
layouts run in the order loop, loop BLAS threads, sweep, sweep fork server, fork pool, then
the reverse (one round), so a change of the host's load falls on all alike. Every run's
point files, CSV files and figure are checked equal to the warm-up's; the benchmark fails
if they are not.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import NamedTuple

from fodiff_experiments.engine import LOCAL_CONFIG, default_workers, open_client, run_sweep
from fodiff_experiments.runner import run_point
from fodiff_experiments.store import SweepStore
from fodiff_experiments.sweep_cli import parser, plan, write_outputs

AXES = ("spray.gamma=0.3:1.0:0.1", "spray.hir=10,15")
LAYOUTS = ("loop", "loop, BLAS threads", "sweep", "sweep, fork server", "fork pool")
SIDES = {"loop": "loop", "loop, BLAS threads": "loop", "sweep": "sweep",
         "sweep, fork server": "forkserver", "fork pool": "pool"}
DERIVED = ("results.csv", "summary.csv", "amount.png")
WARM_UP = "sweep"
"""The layout run once, untimed, before the others: it reads from disk everything any layout
reads, so no timed run pays for that. It does not remove the host's slow minutes: the first
timed runs were still the slowest of their layouts at 22:06 (benchmarks/README.md)."""


class Run(NamedTuple):
    """One run of a layout: its phases' wall seconds and its CPU seconds."""

    phases: dict[str, float]
    cpu: float

    @property
    def wall(self) -> float:
        """The whole timed region."""
        return sum(self.phases.values())


def command_line(out: Path, duration: float) -> argparse.Namespace:
    """The sweep.py command line of the benchmark's points."""
    words = ["static", "--out", str(out), "--duration", str(duration)]
    return parser().parse_args([*words, *(w for axis in AXES for w in ("--set", axis))])


def plain_side(out: Path, duration: float, pool_size: int | None = None) -> Run:
    """The points one after another in this process, then the tables and the figure.

    With ``pool_size`` the points run instead on a pool of that many processes forked from
    this one (no Dask), each document stored as it comes back; the pool is closed and its
    processes waited for inside ``points``, so their CPU is counted.
    """
    cpu, start = cpu_seconds(), time.perf_counter()
    points = plan(command_line(out, duration))
    store = SweepStore(out)
    planned = time.perf_counter()
    if pool_size is None:
        for point in points:
            store.write(run_point(point))
    else:
        pool = multiprocessing.get_context("fork").Pool(pool_size)
        for document in pool.imap_unordered(run_point, points):
            store.write(document)
        pool.close()
        pool.join()
    ran = time.perf_counter()
    write_outputs(points, store)
    end = time.perf_counter()
    phases = {"plan": planned - start, "points": ran - planned, "outputs": end - ran}
    return Run(phases, cpu_seconds() - cpu)


def sweep_side(out: Path, duration: float, workers: int, *, fork_server: bool = False) -> Run:
    """What sweep.py does: the points on a new LocalCluster, then the tables and the figure.

    CPU: this process's (scheduler, client, writing) and its children's (the workers and
    their keepers, all ended and waited for when the cluster closes). ``start`` ends when
    the last worker registered with the scheduler (its event log); the points are sent once
    every worker runs, a few milliseconds later. With ``fork_server`` an idle thread runs
    first, so the cluster's workers come from Dask's fork server (as in a process with
    threads); their CPU is then read before they stop, and the fork server's own (its
    imports) is not counted.
    """
    if fork_server:
        threading.Thread(target=threading.Event().wait, daemon=True).start()
    cpu, start = cpu_seconds(), time.perf_counter()
    points = plan(command_line(out, duration))
    store = SweepStore(out)
    planned, planned_clock = time.perf_counter(), time.time()
    with open_client(workers) as client:
        outcome = run_sweep(points, store, client, stream=sys.stderr)
        ran = time.perf_counter()
        registered = [when for when, event in client.get_events("all")
                      if event.get("action") == "add-worker"]
        unreaped = sum(client.run(time.process_time).values()) if fork_server else 0.0
        asked = time.perf_counter() - ran  # the benchmark's own questions, not sweep.py's
    stopped = time.perf_counter()
    if outcome.failures:
        raise RuntimeError(f"points failed: {outcome.failures}")
    write_outputs(points, store)
    end = time.perf_counter()
    up = planned + max(registered) - planned_clock
    phases = {"plan": planned - start, "start": up - planned, "points": ran - up,
              "stop": stopped - ran - asked, "outputs": end - stopped}
    return Run(phases, cpu_seconds() - cpu + unreaped)


def cpu_seconds() -> float:
    """CPU seconds of this process (all its threads) and of its children waited for."""
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + children.ru_utime + children.ru_stime


def one_thread_environment() -> dict[str, str]:
    """One BLAS thread: what the local cluster's fork server gives a worker, env.sh a command."""
    environ = LOCAL_CONFIG["distributed.nanny.pre-spawn-environ"]
    assert isinstance(environ, dict)
    return {key: str(value) for key, value in environ.items()}


def run_layout(layout: str, out: Path, duration: float, workers: int) -> Run:
    """Run one layout in a fresh process; its progress bar and logs are discarded."""
    environment = {key: value for key, value in os.environ.items()
                   if key not in one_thread_environment()}
    if layout != "loop, BLAS threads":
        environment.update(one_thread_environment())
    done = subprocess.run(
        [sys.executable, __file__, "--side", SIDES[layout], "--out", str(out),
         "--duration", str(duration), "--workers", str(workers)],
        env=environment, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
        check=True, timeout=1800,
    )
    measured = json.loads(done.stdout.splitlines()[-1])
    return Run(measured["phases"], measured["cpu"])


def outputs(out: Path, duration: float) -> tuple[list[object], list[bytes]]:
    """The point documents (in point order), the CSV files and the figure a run wrote."""
    store = SweepStore(out)
    documents: list[object] = [store.read(p) for p in plan(command_line(out, duration))]
    return documents, [(out / name).read_bytes() for name in DERIVED]


def report(runs: dict[str, list[Run]], workers: int) -> None:
    """Print each layout's wall, phases and CPU, and the speed-ups."""
    for layout in LAYOUTS:
        pair = runs[layout]
        wall = statistics.mean(run.wall for run in pair)
        cpu = statistics.mean(run.cpu for run in pair)
        phases = {name: statistics.mean(run.phases[name] for run in pair)
                  for name in pair[0].phases}
        each = ", ".join(f"{run.wall:.2f}" for run in pair)
        print(f"{layout + ':':<20} {wall:6.2f} s wall ({each}), {cpu:6.2f} s CPU, "
              f"{cpu / wall:.2f} CPUs busy")
        print(" " * 21 + "  ".join(f"{name} {seconds:.2f}" for name, seconds in phases.items()))
    for sweep in LAYOUTS[2:]:
        parallel = statistics.mean(run.wall for run in runs[sweep])
        for loop in LAYOUTS[:2]:
            serial = statistics.mean(run.wall for run in runs[loop])
            print(f"speed-up of the {sweep} on {workers} workers over the {loop}: "
                  f"{serial / parallel:.2f}x")


def main() -> None:
    """Run the layouts side by side and print the comparison (or one side, with --side)."""
    options = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    options.add_argument("--duration", type=float, default=6.0)
    options.add_argument("--workers", type=int, default=default_workers())
    options.add_argument("--rounds", type=int, default=1)
    options.add_argument("--side", choices=sorted(set(SIDES.values())), help=argparse.SUPPRESS)
    options.add_argument("--out", type=Path, help=argparse.SUPPRESS)
    args = options.parse_args()
    if args.side is not None:
        if args.side == "loop":
            run = plain_side(args.out, args.duration)
        elif args.side == "pool":
            run = plain_side(args.out, args.duration, args.workers)
        else:
            run = sweep_side(args.out, args.duration, args.workers,
                             fork_server=args.side == "forkserver")
        print(json.dumps(run._asdict()))
        return
    order = [*LAYOUTS, *reversed(LAYOUTS)] * args.rounds
    runs: dict[str, list[Run]] = {layout: [] for layout in LAYOUTS}
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as folder:
        run_layout(WARM_UP, Path(folder) / "warm-up", args.duration, args.workers)
        reference = outputs(Path(folder) / "warm-up", args.duration)
        for index, layout in enumerate(order):
            out = Path(folder) / f"run{index}"
            runs[layout].append(run_layout(layout, out, args.duration, args.workers))
            if outputs(out, args.duration) != reference:
                raise SystemExit(f"the {layout} run wrote other numbers than the warm-up run")
    count = len(reference[0])
    print(f"{count} points, {args.duration} s each, {args.workers} workers; every run's "
          f"point files, CSV files and figure checked equal; "
          f"load average {load:.1f} before, {os.getloadavg()[0]:.1f} after")
    report(runs, args.workers)


if __name__ == "__main__":
    main()
