"""``replay``: republish a recorded bag on its topics, like ``ros2 bag play --clock``.

The bag's raw CDR bytes are published as they are (no deserialisation), paced by the
recorded timestamps, which are simulated time (the recorder stamps every message with the
latest /clock), at ``rate`` times wall speed; /clock itself is replayed from the recorded clock
messages. The fodiff topics get the graph's QoS (lockstep topics reliable and
transient-local), others a reliable volatile one. Playback ends at the end of the bag (or,
with ``loop``, on Ctrl-C); before returning it waits, bounded, until reliable subscribers
have acknowledged everything.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import rclpy
from fodiff_ros.graph import CLOCK_TOPIC, actuator_of_topic, graph_topics
from fodiff_ros.introspection import message_class
from rclpy.context import Context
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from fodiff_bringup.bag import records, topic_types
from fodiff_bringup.foxglove_replay import replay_served
from fodiff_bringup.serve_options import add_serve_options, serve_options

OTHER_TOPICS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=10,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)
ACK_TIMEOUT = 5.0  # wall seconds to wait for subscribers to acknowledge the last messages
MAX_SLEEP = 0.1  # wall seconds of one pacing sleep (keeps Ctrl-C prompt)
EXIT_OK = 0
EXIT_FAILED = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130


@dataclass(frozen=True)
class Played:
    """What one pass over the bag published."""

    counts: dict[str, int]
    last_time_ns: int


def topic_qos(topics: Iterable[str]) -> dict[str, QoSProfile]:
    """The QoS to publish each of ``topics`` with: the fodiff graph's, else a reliable one."""
    names = list(topics)
    robots = [robot for name in names if (robot := actuator_of_topic(name)) is not None]
    known = graph_topics(max(robots, default=-1) + 1)
    return {name: known[name].qos if name in known else OTHER_TOPICS for name in names}


class Player:
    """Publishers for a bag's topics, and paced playback of its messages."""

    def __init__(self, node: Node, types: dict[str, str]) -> None:
        qos = topic_qos(types)
        self.publishers: dict[str, Publisher[Any]] = {
            topic: node.create_publisher(message_class(type_name), topic, qos[topic])
            for topic, type_name in types.items()
        }
        self.qos = qos

    def wait_for_subscribers(self, topics: Sequence[str], timeout: float) -> list[str]:
        """Wait until each of ``topics`` has a subscriber; return those still without one."""
        deadline = time.monotonic() + timeout
        missing = [topic for topic in topics if topic in self.publishers]
        while True:
            missing = [t for t in missing if self.publishers[t].get_subscription_count() == 0]
            if not missing or time.monotonic() >= deadline:
                return missing
            time.sleep(0.05)

    def play(
        self,
        records: Iterable[tuple[str, int, bytes]],
        rate: float,
        sleep: Callable[[float], None] = time.sleep,
    ) -> Played:
        """Publish ``records`` in order, message time t at wall time ``(t - t_0) / rate``."""
        counts = dict.fromkeys(self.publishers, 0)
        first_ns: int | None = None
        last_ns = 0
        started = time.monotonic()
        for topic, timestamp, data in records:
            if first_ns is None:
                first_ns = timestamp
            if rate > 0.0:
                due = started + (timestamp - first_ns) * 1e-9 / rate
                while (wait := due - time.monotonic()) > 0.0:
                    sleep(min(wait, MAX_SLEEP))
            self.publishers[topic].publish(data)
            counts[topic] += 1
            last_ns = timestamp
        return Played(counts, last_ns)

    def wait_for_acknowledgements(self, timeout: float) -> bool:
        """Wait, bounded, until reliable subscribers acknowledged every message published."""
        deadline = time.monotonic() + timeout
        for topic, publisher in self.publishers.items():
            if self.qos[topic].reliability != ReliabilityPolicy.RELIABLE:
                continue
            remaining = max(0.0, deadline - time.monotonic())
            if not publisher.wait_for_all_acked(Duration(nanoseconds=int(remaining * 1e9))):
                return False
        return True


def replay(
    path: Path,
    *,
    rate: float = 1.0,
    topics: Sequence[str] | None = None,
    loop: bool = False,
    wait_for: Sequence[str] = (),
    wait_timeout: float = 10.0,
    context: Context | None = None,
) -> int:
    """Play the bag at ``path``; return the exit code (see the module docstring).

    Args:
        path: The bag folder.
        rate: Wall speed factor; 0 publishes as fast as possible.
        topics: Only these topics (and /clock); None plays every topic.
        loop: Start again at the end, until interrupted.
        wait_for: Topics that must have a subscriber before playback starts.
        wait_timeout: Wall seconds to wait for them.
        context: An initialised rclpy context to use (None: a new one, shut down after).
    """
    types = topic_types(path)
    selected = None if topics is None else {*topics, CLOCK_TOPIC} & set(types)
    own_context = context is None
    if context is None:
        context = Context()
        rclpy.init(context=context)
    node = Node(f"fodiff_replay_{os.getpid()}", context=context)
    try:
        player = Player(node, {t: types[t] for t in types if selected is None or t in selected})
        missing = player.wait_for_subscribers(list(wait_for), wait_timeout)
        if missing:
            print(f"replay: no subscriber of {', '.join(missing)} within {wait_timeout:g} s",
                  file=sys.stderr)
            return EXIT_FAILED
        while True:
            played = player.play(records(path, selected), rate)
            print(
                f"replay: published {sum(played.counts.values())} messages on "
                f"{len(played.counts)} topics, up to t = {played.last_time_ns * 1e-9:.3f} s",
                file=sys.stderr,
            )
            if not loop:
                break
        if not player.wait_for_acknowledgements(ACK_TIMEOUT):
            print("replay: some subscribers did not acknowledge every message", file=sys.stderr)
        return EXIT_OK
    except (KeyboardInterrupt, ExternalShutdownException):
        print("\nreplay: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        node.destroy_node()
        if own_context:
            context.try_shutdown()


def parser() -> argparse.ArgumentParser:
    """The replay command line."""
    result = argparse.ArgumentParser(
        prog="replay.py",
        description="Republish a recorded fodiff bag on its topics, paced by the recorded "
        "(simulated) time, with /clock from the recorded clock messages, like "
        "'ros2 bag play --clock'.",
    )
    result.add_argument("bag", type=Path, help="bag folder (rosbag2 layout, MCAP)")
    result.add_argument(
        "--rate",
        type=float,
        default=1.0,
        help="multiple of wall speed (default 1.0; 0: as fast as possible)",
    )
    result.add_argument(
        "--topics", nargs="+", metavar="T", help="play only these topics (/clock always)"
    )
    result.add_argument("--loop", action="store_true", help="play again and again until Ctrl-C")
    result.add_argument(
        "--wait-for",
        nargs="+",
        default=[],
        metavar="T",
        help="before playing, wait until each of these topics has a subscriber",
    )
    result.add_argument(
        "--wait-timeout",
        type=float,
        default=10.0,
        help="wall seconds to wait for --wait-for subscribers (default 10; exit 1 after)",
    )
    add_serve_options(
        result, "the bag instead of publishing it, with playback control, until Ctrl-C"
    )
    return result


def main(argv: Sequence[str] | None = None) -> int:
    """Run the replay command line ``argv``; return the exit code."""
    options = parser().parse_args(sys.argv[1:] if argv is None else argv)
    if options.rate < 0.0 or options.wait_timeout < 0.0:
        print("replay: --rate and --wait-timeout must be >= 0", file=sys.stderr)
        return EXIT_USAGE
    if not (options.bag / "metadata.yaml").is_file() and not any(options.bag.glob("*.mcap")):
        print(
            f"replay: {options.bag} is not a bag folder (no metadata.yaml, no .mcap)",
            file=sys.stderr,
        )
        return EXIT_USAGE

    serve = serve_options(options)
    if serve is not None:
        if options.topics or options.wait_for or options.loop:
            print("replay: --foxglove serves every topic: no --topics, --wait-for, --loop",
                  file=sys.stderr)
            return EXIT_USAGE
        return replay_served(options.bag, serve, options.rate)

    def absolute(names: Sequence[str]) -> list[str]:
        return [name if name.startswith("/") else f"/{name}" for name in names]

    return replay(
        options.bag,
        rate=options.rate,
        topics=None if options.topics is None else absolute(options.topics),
        loop=options.loop,
        wait_for=absolute(options.wait_for),
        wait_timeout=options.wait_timeout,
    )

