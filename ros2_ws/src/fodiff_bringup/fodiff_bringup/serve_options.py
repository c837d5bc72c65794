"""The Foxglove server's command-line options and topics, without the Foxglove SDK.

``run_system`` adds ``--foxglove`` to every run's command line: kept apart from
``foxglove_server``, a run that serves nothing (a headless one) does not load the SDK's
native extension.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from dataclasses import dataclass

from fodiff_ros.graph import graph_topics

DEFAULT_HOST = "127.0.0.1"  # this machine only: the server has no authentication
DEFAULT_PORT = 8765  # Foxglove's default for ws://localhost:8765


def served_topics(robot_count: int) -> Iterator[tuple[str, str]]:
    """(topic, ROS type) of every topic the graph of ``robot_count`` robots publishes."""
    for topic in graph_topics(robot_count).values():
        yield topic.name, topic.type_name


@dataclass(frozen=True)
class ServeOptions:
    """Where the server listens."""

    host: str = DEFAULT_HOST
    port: int = DEFAULT_PORT  # 0: any free port


def add_address_options(parser: argparse.ArgumentParser, prefix: str) -> None:
    """Add ``{prefix}port`` and ``{prefix}host``, the server's address, to ``parser``."""
    parser.add_argument(
        f"{prefix}port",
        type=int,
        default=DEFAULT_PORT,
        help=f"port of the Foxglove server (default {DEFAULT_PORT}; 0: any free port)",
    )
    parser.add_argument(
        f"{prefix}host",
        default=DEFAULT_HOST,
        help=f"address the Foxglove server binds (default {DEFAULT_HOST}: this machine only; "
        "0.0.0.0 serves every network, unauthenticated)",
    )


def add_serve_options(parser: argparse.ArgumentParser, what: str) -> None:
    """Add ``--foxglove``, ``--foxglove-port`` and ``--foxglove-host`` to ``parser``."""
    parser.add_argument(
        "--foxglove",
        action="store_true",
        help=f"serve {what} to the Foxglove app over WebSocket (ws://localhost:8765)",
    )
    add_address_options(parser, "--foxglove-")


def serve_options(options: argparse.Namespace) -> ServeOptions | None:
    """The server the command line asks for (None: no ``--foxglove``)."""
    if not options.foxglove:
        return None
    return ServeOptions(options.foxglove_host, options.foxglove_port)
