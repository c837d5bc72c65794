"""``main()`` of a fodiff node process: init, spin until the node finishes, exit code.

A bad parameter stops the process with exit code 2 and a one-line message naming the
parameter and its allowed range; Ctrl-C or SIGTERM end it cleanly with exit code 130. The ROS
cleanup at the end is bounded in time: a process whose cleanup hangs prints where and exits
with code 1.
The process is tuned first (``fodiff_ros.tuning``): its threads run under SCHED_BATCH unless
``FODIFF_SCHEDULING=default``, and its writers take fodiff's Fast DDS profile unless the user
names their own.
"""

from __future__ import annotations

import faulthandler
import sys
import time
from collections.abc import Callable, Sequence

import rclpy
from fodiff_core.errors import ParameterError
from rclpy.executors import ExternalShutdownException

from fodiff_ros.cli import node_arguments
from fodiff_ros.errors import TuningError
from fodiff_ros.executors import make_executor
from fodiff_ros.lockstep_node import EXIT_BAD_PARAMETER, EXIT_INTERRUPTED, LockstepNode
from fodiff_ros.tuning import Tuning, apply_scheduling, use_fodiff_profile

# After finishing, keep serving a moment so the last messages reach their subscribers.
LINGER_SECONDS = 0.5
# Longest wall time of the ROS cleanup (executor, node, context). Fast DDS can livelock
# there: seen here once after a complete run, rmw's destroy_participant spinning at 100% CPU
# in DomainParticipant::set_listener for minutes, holding the GIL, which kept the process
# (and the launcher waiting for its exit code) alive. faulthandler's watchdog is a C thread
# that needs no GIL: it prints where the cleanup hangs and exits with code 1.
CLEANUP_SECONDS = 10.0


def bound_cleanup() -> None:
    """Arm the watchdog over the ROS cleanup that follows (``end_cleanup`` disarms it)."""
    faulthandler.dump_traceback_later(CLEANUP_SECONDS, exit=True, file=sys.stderr)


def end_cleanup() -> None:
    """Disarm the watchdog of ``bound_cleanup``."""
    faulthandler.cancel_dump_traceback_later()


def run_node(factory: Callable[[], LockstepNode], args: Sequence[str] | None = None) -> int:
    """Create the node with ``factory`` and spin it until it finishes; return the exit code."""
    # Both before the ROS context exists: its threads inherit the policy, and Fast DDS reads
    # the profile when it creates the participant.
    try:
        apply_scheduling(Tuning.from_environment())
    except TuningError as err:
        print(f"bad parameter: {err}", file=sys.stderr)
        return EXIT_BAD_PARAMETER
    use_fodiff_profile()
    try:
        with rclpy.init(args=None if args is None else list(args)):
            try:
                node = factory()
            except ParameterError as err:
                print(f"bad parameter: {err}", file=sys.stderr)
                bound_cleanup()
                return EXIT_BAD_PARAMETER
            executor = make_executor()
            executor.add_node(node)
            try:
                while rclpy.ok() and not node.finished:
                    executor.spin_once(timeout_sec=0.1)
                linger_until = time.monotonic() + LINGER_SECONDS
                while rclpy.ok() and time.monotonic() < linger_until:
                    executor.spin_once(timeout_sec=0.05)
            except Exception:
                # A callback that publishes while Ctrl-C shuts the context down under it
                # raises (seen: "publisher's context is invalid"): that is the interruption.
                if rclpy.ok():
                    raise
                return EXIT_INTERRUPTED
            finally:
                bound_cleanup()
                executor.shutdown()
                node.destroy_node()
            return node.exit_code
    except (KeyboardInterrupt, ExternalShutdownException):
        return EXIT_INTERRUPTED
    finally:
        end_cleanup()


def main_for(
    factory: Callable[[], LockstepNode], description: str, *, robot_id: bool = False
) -> Callable[[], None]:
    """The ``main`` of a node process: its console script, ``python -m`` and scripts/run_*.py.

    It parses the command line of ``fodiff_ros.cli`` (``--params``, ``--id`` if ``robot_id``,
    ``--ros-args``), runs the node and exits with its exit code.
    """

    def main() -> None:
        program, *argv = sys.argv
        sys.exit(run_node(factory, node_arguments(program, description, argv, robot_id=robot_id)))

    return main
