"""``record``: record a graph started by hand (nodes one by one, several hosts) to MCAP.

The bag is the one ``run_system.py --bag`` writes: every topic of the graph as raw CDR,
stamped with simulated time. Start it before the field, and give the field
``-p lockstep.listeners:=1`` so that it waits for the recorder before step 0. With
``--scenario`` (the nodes' parameter file or a preset) the bag stores the scenario and the
recorder ends by itself once the run's last step is in; else it records until Ctrl-C or
SIGTERM, which finish the bag. Exit code 0 when the bag is finished, 2 for bad arguments.
"""

from __future__ import annotations

import argparse
import signal
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import rclpy
from fodiff_core.errors import ParameterError
from fodiff_core.scenario import load_scenario, scenario_yaml
from fodiff_ros.executors import make_executor
from fodiff_ros.graph import graph_topics
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException

from fodiff_bringup.recorder import RecorderNode
from fodiff_bringup.system import interrupt

# Wall seconds the recorder keeps recording after the last step's /clock: the step's
# coverage and sprays, and the events, are still on their way.
LINGER = 2.0
SPIN_PERIOD = 0.1  # wall seconds between two checks whether the run is over


def parser() -> argparse.ArgumentParser:
    """The record command line."""
    result = argparse.ArgumentParser(
        prog="record.py",
        description="Record the fodiff graph running on this ROS domain to a new MCAP bag "
        "folder, as run_system.py --bag does. Give the field -p lockstep.listeners:=1.",
    )
    result.add_argument("out", type=Path, help="the new bag folder (must not exist)")
    result.add_argument(
        "--topics", nargs="+", help="record only these topics (default: every topic)"
    )
    result.add_argument(
        "--scenario",
        help="the nodes' parameter file or a preset: stored in the bag, and the recording "
        "ends once the run's last step is in (default: record until Ctrl-C)",
    )
    result.add_argument(
        "--robots", type=int, default=4, help="robots of the graph, without --scenario (default 4)"
    )
    return result


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line ``argv``; return the exit code."""
    options = parser().parse_args(argv)
    try:
        scenario = None if options.scenario is None else load_scenario(options.scenario)
    except (ParameterError, FileNotFoundError) as err:
        print(f"record: {err}", file=sys.stderr)
        return 2
    if options.out.exists():
        print(f"record: {options.out} exists already; not overwriting it", file=sys.stderr)
        return 2
    robots = options.robots if scenario is None else scenario.robots.count
    topics = graph_topics(robots)
    if options.topics:
        unknown = sorted(set(options.topics) - set(topics))
        if unknown:
            print(f"record: unknown topics {unknown}; allowed: {sorted(topics)}", file=sys.stderr)
            return 2
        topics = {name: topics[name] for name in options.topics}
    options.out.parent.mkdir(parents=True, exist_ok=True)
    context = Context()
    rclpy.init(context=context)
    recorder = RecorderNode(
        options.out,
        topics,
        scenario_yaml=None if scenario is None else scenario_yaml(scenario),
        discover_new=not options.topics,
        context=context,
    )
    executor = make_executor(context)
    executor.add_node(recorder)
    last_ns = None if scenario is None else round(scenario.run.duration * 1e9)
    previous = signal.signal(signal.SIGTERM, interrupt)
    print(f"record: recording to {options.out}", file=sys.stderr)
    try:
        done_at = None
        while context.ok() and (done_at is None or time.monotonic() < done_at):
            executor.spin_once(timeout_sec=SPIN_PERIOD)
            if done_at is None and last_ns is not None and recorder.sim_time_ns >= last_ns:
                done_at = time.monotonic() + LINGER
    except (KeyboardInterrupt, ExternalShutdownException):
        pass  # Ctrl-C or SIGTERM: the recording ends here, the bag is finished below
    finally:
        signal.signal(signal.SIGTERM, previous)
        recorder.close()
        executor.shutdown()
        recorder.destroy_node()
        context.try_shutdown()
    print(f"record: bag written to {options.out}", file=sys.stderr)
    return 0
