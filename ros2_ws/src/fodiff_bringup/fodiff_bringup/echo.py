"""``echo``: print a topic's messages as YAML, like ``ros2 topic echo`` (absent from PyPI).

Live: waits (bounded by ``--timeout``) for a publisher of the topic, takes the message type
from the graph, subscribes with a QoS matching the publishers (transient-local ones replay
their history to us) and prints each message followed by ``---``. With ``--bag`` it prints
the topic's messages from a recorded bag instead.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, TextIO

import rclpy
from fodiff_ros.introspection import matching_qos, message_class
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

from fodiff_bringup.message_yaml import DEFAULT_TRUNCATE_LENGTH, echo_text

DEPTH = 100  # subscriber history: room for a transient-local publisher's retained samples
EXIT_OK = 0
EXIT_NO_DATA = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130

Printer = Callable[[Any], bool]  # prints one message; returns False to stop


def absolute_topic(name: str) -> str:
    """``name`` as an absolute topic name (``field/state`` -> ``/field/state``)."""
    return name if name.startswith("/") else f"/{name}"


def topic_type(node: Node, topic: str) -> str | None:
    """The type of ``topic`` if the graph has a publisher of it, else None."""
    if not node.get_publishers_info_by_topic(topic):
        return None
    for name, types in node.get_topic_names_and_types():
        if name == topic and types:
            return str(types[0])
    return None


def make_printer(
    stream: TextIO, *, once: bool, truncate_length: int | None, no_arr: bool
) -> Printer:
    """A callback printing each message as ros2 topic echo does; False once done."""

    def show(message: Any) -> bool:
        stream.write(echo_text(message, truncate_length=truncate_length, no_arr=no_arr))
        stream.flush()
        return not once

    return show


def echo_live(topic: str, printer: Printer, timeout: float, *, once: bool) -> int:
    """Subscribe to ``topic`` and print its messages; the exit code.

    ``timeout`` bounds the wait for a publisher and, with ``once``, for the first message;
    without ``once`` the echo goes on until Ctrl-C.
    """
    context = Context()
    rclpy.init(context=context)
    node = Node(f"fodiff_echo_{os.getpid()}", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    done = False

    def on_message(message: Any) -> None:
        nonlocal done
        if not done and not printer(message):
            done = True

    try:
        deadline = time.monotonic() + timeout
        type_name = topic_type(node, topic)
        while type_name is None and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
            type_name = topic_type(node, topic)
        if type_name is None:
            print(f"echo: no publisher of {topic} appeared within {timeout:g} s", file=sys.stderr)
            return EXIT_NO_DATA
        qos = matching_qos(node, topic, depth=DEPTH)
        assert qos is not None  # a publisher exists
        node.create_subscription(message_class(type_name), topic, on_message, qos)
        while not done and context.ok() and (not once or time.monotonic() < deadline):
            executor.spin_once(timeout_sec=0.05)
        if once and not done:
            print(f"echo: no message on {topic} within {timeout:g} s", file=sys.stderr)
            return EXIT_NO_DATA
        return EXIT_OK
    except (KeyboardInterrupt, ExternalShutdownException):
        return EXIT_INTERRUPTED
    finally:
        executor.shutdown()
        node.destroy_node()
        context.try_shutdown()


def echo_bag(path: Path, topic: str, printer: Printer) -> int:
    """Print the messages on ``topic`` in the bag at ``path``; the exit code."""
    from fodiff_bringup.bag import messages  # noqa: PLC0415  (rosbags only when asked)

    found = False
    for name, _, message in messages(path):
        if name != topic:
            continue
        found = True
        if not printer(message):
            break
    if not found:
        print(f"echo: the bag {path} has no message on {topic}", file=sys.stderr)
        return EXIT_NO_DATA
    return EXIT_OK


def parser() -> argparse.ArgumentParser:
    """The echo command line."""
    result = argparse.ArgumentParser(
        prog="echo.py",
        description="Print a topic's messages as YAML, each followed by '---' (the output "
        "of 'ros2 topic echo'); the message type is taken from the graph (or the bag).",
    )
    result.add_argument("topic", help="topic name, e.g. /field/state")
    result.add_argument("--once", action="store_true", help="print one message, then exit")
    result.add_argument(
        "--timeout",
        type=float,
        default=10.0,
        help="wall seconds to wait for a publisher (and, with --once, for the message); "
        "exit 1 if none (default 10)",
    )
    result.add_argument(
        "--no-arr", action="store_true", help="show sequences as their type and length only"
    )
    result.add_argument(
        "--truncate-length",
        type=int,
        default=DEFAULT_TRUNCATE_LENGTH,
        help="cut sequences and strings longer than this (default %(default)s)",
    )
    result.add_argument("--full-length", action="store_true", help="never cut (as ros2 echo)")
    result.add_argument("--bag", type=Path, help="print the topic's messages from this bag")
    return result


def main(argv: Sequence[str] | None = None) -> int:
    """Run the echo command line ``argv``; return the exit code."""
    options = parser().parse_args(sys.argv[1:] if argv is None else argv)
    if options.timeout <= 0 or options.truncate_length < 0:
        print("echo: --timeout must be > 0 and --truncate-length >= 0", file=sys.stderr)
        return EXIT_USAGE
    topic = absolute_topic(options.topic)
    printer = make_printer(
        sys.stdout,
        once=options.once,
        truncate_length=None if options.full_length else options.truncate_length,
        no_arr=options.no_arr,
    )
    try:
        if options.bag is not None:
            if not options.bag.exists():
                print(f"echo: no bag at {options.bag}", file=sys.stderr)
                return EXIT_USAGE
            return echo_bag(options.bag, topic, printer)
        return echo_live(topic, printer, options.timeout, once=options.once)
    except BrokenPipeError:  # e.g. piped into head: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
