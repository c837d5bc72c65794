"""``foxglove_bridge``: serve a running graph's topics to the Foxglove app, until Ctrl-C.

For a graph started by hand (``run_field.py``, ``run_coordinator.py``, ``run_actuator.py``),
as ``run_system.py --foxglove --processes`` does for its own: a live view node advertises the
graph's topics at once and any other as it appears, and subscribes over DDS to those a
client watches.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import rclpy
from fodiff_ros.executors import make_executor
from fodiff_ros.graph import graph_topics
from fodiff_ros.runner import bound_cleanup, end_cleanup
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException

from fodiff_bringup.foxglove_server import LiveServer, ServeError
from fodiff_bringup.live_view import LiveViewNode
from fodiff_bringup.serve_options import ServeOptions, add_address_options, served_topics

EXIT_USAGE = 2
EXIT_INTERRUPTED = 130


def parser() -> argparse.ArgumentParser:
    """The foxglove_bridge command line."""
    result = argparse.ArgumentParser(
        prog="foxglove_bridge.py",
        description="Serve the topics of a running fodiff graph (ROS_DOMAIN_ID as the nodes') "
        "to the Foxglove app over WebSocket, on simulated time, until Ctrl-C.",
    )
    result.add_argument(
        "--robots",
        type=int,
        default=4,
        help="robots of the graph, whose topics are offered before they appear (default 4; "
        "topics of more robots are served as they appear)",
    )
    add_address_options(result, "--")
    return result


def main(argv: Sequence[str] | None = None) -> int:
    """Run the foxglove_bridge command line ``argv``; return the exit code."""
    options = parser().parse_args(sys.argv[1:] if argv is None else argv)
    if options.robots < 0:
        print(f"foxglove_bridge: --robots {options.robots} must be >= 0", file=sys.stderr)
        return EXIT_USAGE
    try:
        server = LiveServer(
            ServeOptions(options.host, options.port), served_topics(options.robots)
        )
    except ServeError as err:
        print(f"foxglove_bridge: {err}", file=sys.stderr)
        return EXIT_USAGE
    context = Context()
    rclpy.init(context=context)
    executor = make_executor(context)
    node = LiveViewNode(server, graph_topics(options.robots), context=context)
    executor.add_node(node)
    print(f"foxglove_bridge: serving the graph's topics to Foxglove at {server.url}",
          file=sys.stderr)
    try:
        while context.ok():  # Ctrl-C shuts the context down (or raises)
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        print("\nfoxglove_bridge: interrupted", file=sys.stderr)
        bound_cleanup()  # Fast DDS's teardown can hang; then this process ends with code 1
        try:
            executor.shutdown()
            node.destroy_node()
            context.try_shutdown()
            server.stop()
        finally:
            end_cleanup()
    return EXIT_INTERRUPTED
