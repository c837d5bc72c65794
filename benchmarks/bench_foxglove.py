"""What the live Foxglove view costs the lockstep: the one-process run with and without it.

The 6 s static scenario runs in one process as ``run_system.py`` runs it (monitor on
field/state only), plain and with ``--foxglove``: the live view in the monitor's process and
a WebSocket client in a process of its own (as the Foxglove app would be), reading every
frame, subscribed to what the shipped layout foxglove/fodiff.json shows (image, markers,
field/state, the sprays), or to every channel. There the nodes build a message of a watched
channel for the view at most every DISPLAY_PERIOD of wall time (and all of the last step);
two more rows for comparison: ``--foxglove`` with no client, and ``--bag`` instead (every
message built and published over DDS). The layouts run interleaved (the machine is shared
and noisy: compare the ratios, not the absolute numbers); the stepping time runs from
FieldState(0) to FieldState(n) at the monitor, and the CPU seconds this process spent
meanwhile (less disturbed by the other processes of the machine). Target: with a client
within 10% of the plain run.

Run from the repository root, inside the environment (``source scripts/env.sh``):
    python benchmarks/bench_foxglove.py [--repeat N]
"""

from __future__ import annotations

import argparse
import asyncio
import itertools
import json
import multiprocessing
import os
import statistics
import tempfile
import time
from collections.abc import Callable
from functools import partial
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any, NamedTuple

import websockets
from bench_system import StepClock
from fodiff_bringup.foxglove_server import LiveServer
from fodiff_bringup.launch import run_in_process
from fodiff_bringup.serve_options import ServeOptions, served_topics
from fodiff_core.scenario import Scenario, preset
from fodiff_core.system import FieldSnapshot

TARGET = 1.10  # with / without
LAYOUT = Path(__file__).resolve().parents[1] / "foxglove" / "fodiff.json"
LAYOUT_ROW = "--foxglove, layout's client"
EVERY_ROW = "--foxglove, every channel"
CLIENT_TIMEOUT = 60.0  # wall seconds the client may wait for the server to go


def layout_topics(path: Path) -> set[str]:
    """The topics the panels of the Foxglove layout at ``path`` show."""
    topics: set[str] = set()
    for config in json.loads(path.read_text(encoding="utf-8"))["configById"].values():
        if "imageMode" in config:
            topics.add(config["imageMode"]["imageTopic"])
        topics.update(config.get("topics", {}))
        topics.update(entry["value"].partition(".")[0] for entry in config.get("paths", []))
    return topics


async def _read(url: str, topics: set[str], report: Connection) -> None:
    frames = 0
    async with websockets.connect(url, subprotocols=["foxglove.sdk.v1"]) as socket:
        advertised: dict[str, int] = {}
        while not topics <= set(advertised):
            text = json.loads(await socket.recv())
            if text["op"] == "advertise":
                advertised.update({channel["topic"]: channel["id"] for channel in text["channels"]})
        subscriptions = [
            {"id": i, "channelId": advertised[topic]} for i, topic in enumerate(sorted(topics))
        ]
        await socket.send(json.dumps({"op": "subscribe", "subscriptions": subscriptions}))
        report.send("subscribed")
        try:
            while True:
                frame = await asyncio.wait_for(socket.recv(), CLIENT_TIMEOUT)
                frames += isinstance(frame, bytes) and frame[0] == 1
        except websockets.ConnectionClosed:
            pass  # the server stopped: the run is over
    report.send((frames, time.process_time()))


def client(url: str, topics: set[str], report: Connection) -> None:
    """A Foxglove client: subscribe to ``topics``, count the message frames until closed."""
    asyncio.run(_read(url, topics, report))


class Run(NamedTuple):
    """One run: stepping seconds (wall), this process's CPU seconds meanwhile (every thread:
    the executor's, DDS's, the server's), and the frames the client received."""

    seconds: float
    cpu: float
    frames: int = 0


class CpuStepClock(StepClock):
    """A StepClock that also notes this process's CPU time at both ends."""

    def __init__(self, n_steps: int) -> None:
        super().__init__(n_steps)
        self.cpu: list[float] = []

    def __call__(self, snapshot: FieldSnapshot) -> None:
        first = snapshot.step == 0 and not self.cpu
        if first or (snapshot.step == self.n_steps and len(self.cpu) == 1):
            self.cpu.append(time.process_time())
        super().__call__(snapshot)


def stepping(scenario: Scenario, **options: Any) -> Run:
    """The stepping of the one-process run with ``options`` (of ``run_in_process``)."""
    clock = CpuStepClock(scenario.n_steps)
    outcome = run_in_process(
        scenario, progress=clock, metrics_only=True, wall_timeout=300.0, **options
    )
    if not outcome.complete:
        raise RuntimeError(f"the run failed: {outcome.failures}")
    return Run(clock.stepping(), clock.cpu[-1] - clock.cpu[0])


def plain(scenario: Scenario) -> Run:
    """The run without the live view."""
    return stepping(scenario)


def recorded(scenario: Scenario) -> Run:
    """The run recorded to a bag instead."""
    with tempfile.TemporaryDirectory(prefix="fodiff-bench-") as scratch:
        return stepping(scenario, bag=Path(scratch) / "bag")


def unwatched(scenario: Scenario) -> Run:
    """The run served live, no client connected."""
    server = LiveServer(ServeOptions(port=0), served_topics(scenario.robots.count))
    try:
        return stepping(scenario, live=server)
    finally:
        server.stop()


def served(scenario: Scenario, topics: set[str]) -> Run:
    """Stepping seconds of the run served live to a client watching ``topics``, and the
    frames it received."""
    server = LiveServer(ServeOptions(port=0), served_topics(scenario.robots.count))
    spawn = multiprocessing.get_context("spawn")  # no fork of a process with DDS threads
    ours, theirs = spawn.Pipe()
    reader = spawn.Process(target=client, args=(server.url, topics, theirs))
    reader.start()
    try:
        if not ours.poll(CLIENT_TIMEOUT) or ours.recv() != "subscribed":
            raise RuntimeError("the client did not subscribe")
        run = stepping(scenario, live=server)
    finally:
        server.stop()
    frames, client_cpu = ours.recv() if ours.poll(CLIENT_TIMEOUT) else (-1, 0.0)
    print(
        f"bench_foxglove: {len(topics)} channels watched: the client took {client_cpu:.2f} s "
        f"of CPU for {frames} frames"
    )
    reader.join(CLIENT_TIMEOUT)
    if reader.is_alive():
        reader.kill()  # ours, by its handle
    return run._replace(frames=frames)


def main() -> None:
    """Run every layout ``--repeat`` times, interleaved; print the medians and the ratios."""
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--repeat", type=int, default=5, help="runs of each (default 5)")
    arguments = options.parse_args()
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    scenario = preset("static")
    shown = layout_topics(LAYOUT)
    every = {topic for topic, _ in served_topics(scenario.robots.count)}
    layouts: dict[str, Callable[[Scenario], Run]] = {
        "one process": plain,
        LAYOUT_ROW: partial(served, topics=shown),
        EVERY_ROW: partial(served, topics=every),
        "--foxglove, no client": unwatched,
        "--bag instead": recorded,
    }
    runs: dict[str, list[Run]] = {name: [] for name in layouts}
    # Domains 1 to 9 (the tests take 10 to 232), a new one for every run, as bench_system.py.
    runs_started = itertools.count(os.getpid())
    for _ in range(arguments.repeat):
        for name, layout in layouts.items():
            os.environ["ROS_DOMAIN_ID"] = str(1 + next(runs_started) % 9)
            runs[name].append(layout(scenario))
    print(
        f"static: {scenario.n_steps} steps, {scenario.run.duration} s simulated, "
        f"{arguments.repeat} interleaved rounds; / plain: the median of each round's ratio to "
        "its plain run; best: the fastest run"
    )
    print(
        f"{'layout':>28}  {'stepping s':>10}  {'/ plain':>7}  {'best s':>6}  {'/ plain':>7}  "
        f"{'CPU s':>6}  {'/ plain':>7}  {'frames':>6}"
    )
    base = runs["one process"]

    def paired(name: str, measure: Callable[[Run], float]) -> float:
        pairs = zip(runs[name], base, strict=True)
        return statistics.median(measure(run) / measure(plain_run) for run, plain_run in pairs)

    def seconds(run: Run) -> float:
        return run.seconds

    def cpu(run: Run) -> float:
        return run.cpu

    best_plain = min(run.seconds for run in base)
    for name, results in runs.items():
        frames = min(run.frames for run in results)  # of the client, the fewest of the runs
        best = min(run.seconds for run in results)
        print(
            f"{name:>28}  {statistics.median(map(seconds, results)):10.2f}  "
            f"{paired(name, seconds):7.2f}  {best:6.2f}  {best / best_plain:7.2f}  "
            f"{statistics.median(map(cpu, results)):6.2f}  {paired(name, cpu):7.2f}  "
            f"{frames:6d}"
        )
    ratios = [paired(row, seconds) for row in (LAYOUT_ROW, EVERY_ROW)]
    verdicts = ["met" if ratio <= TARGET else "missed" for ratio in ratios]
    print(
        f"with / without (target {TARGET:.2f}): the layout's {len(shown)} channels "
        f"{ratios[0]:.2f} ({verdicts[0]}), every channel {ratios[1]:.2f} ({verdicts[1]})"
    )


if __name__ == "__main__":
    main()
