"""Serve a recorded bag to the Foxglove app, with its time range and playback control.

The bag's time range is announced in the server info (``dataStartTime``/``dataEndTime``),
which makes the app show a playback bar; its play, pause, speed and seek requests drive the
playback (``playbackControl``). Playback starts when the first client subscribes to a
channel, paced by the recorded (simulated) timestamps; at the end it waits for a seek or a
play request (which starts again from the beginning) until Ctrl-C.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable, Iterable
from pathlib import Path

from foxglove.websocket import (
    ChannelView,
    Client,
    PlaybackCommand,
    PlaybackControlRequest,
    PlaybackState,
    PlaybackStatus,
)

from fodiff_bringup.bag import records, topic_types
from fodiff_bringup.foxglove_server import LiveServer, ServeError, Subscriptions
from fodiff_bringup.serve_options import ServeOptions

EXIT_USAGE = 2
EXIT_INTERRUPTED = 130

IDLE_WAIT = 0.05  # wall seconds between two looks at the controls while paused
MAX_SLEEP = 0.05  # wall seconds of one pacing sleep (keeps requests and Ctrl-C prompt)


def time_range(path: Path) -> tuple[int, int]:
    """The first and last timestamp (ns) of the bag's messages."""
    stamps = [timestamp for _, timestamp, _ in records(path)]
    return (min(stamps), max(stamps)) if stamps else (0, 0)


class PlaybackControl(Subscriptions):
    """The playback state, set by the clients' requests (server thread), read by the player."""

    def __init__(self, start_ns: int, end_ns: int, speed: float) -> None:
        super().__init__()
        self.start_ns, self.end_ns = start_ns, end_ns
        self.lock = threading.Lock()
        self.playing = False
        self.speed = speed  # multiple of wall speed; 0: as fast as possible
        self.position_ns = start_ns
        self.seek_ns: int | None = None  # a seek not yet carried out
        self.ended = False

    def on_subscribe(self, client: Client, channel: ChannelView) -> None:
        """The first subscription starts the playback."""
        super().on_subscribe(client, channel)
        with self.lock:
            if not self.ended and self.position_ns == self.start_ns:
                self.playing = True

    def on_playback_control_request(self, request: PlaybackControlRequest) -> PlaybackState:
        """Play, pause, change speed, seek; answer with the new state."""
        with self.lock:
            self.playing = request.playback_command == PlaybackCommand.Play
            if request.playback_speed > 0.0:
                self.speed = request.playback_speed
            if request.seek_time is not None:
                self.seek_ns = min(max(request.seek_time, self.start_ns), self.end_ns)
            elif self.playing and self.ended:
                self.seek_ns = self.start_ns  # play after the end: from the beginning
            return self.state(request.request_id, did_seek=request.seek_time is not None)

    def state(self, request_id: str | None, *, did_seek: bool = False) -> PlaybackState:
        """The playback state to tell the clients (``request_id``: the request answered)."""
        status = (
            PlaybackStatus.Ended
            if self.ended and self.seek_ns is None
            else PlaybackStatus.Playing
            if self.playing
            else PlaybackStatus.Paused
        )
        position = self.position_ns if self.seek_ns is None else self.seek_ns
        return PlaybackState(status, position, self.speed, did_seek, request_id)


def replay_served(path: Path, options: ServeOptions, speed: float) -> int:
    """``replay.py --foxglove``: serve the bag until Ctrl-C; return the exit code."""

    def announce(server: LiveServer) -> None:
        print(f"replay: serving {path} to Foxglove at {server.url}", file=sys.stderr)

    try:
        serve_bag(path, options, speed, announce)
    except ServeError as err:
        print(f"replay: {err}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("\nreplay: interrupted", file=sys.stderr)
    return EXIT_INTERRUPTED


def serve_bag(
    path: Path,
    options: ServeOptions,
    speed: float,
    announce: Callable[[LiveServer], None],
) -> None:
    """Serve the bag at ``path`` until interrupted (KeyboardInterrupt).

    Raises:
        ServeError: the server cannot start.
    """
    start_ns, end_ns = time_range(path)
    control = PlaybackControl(start_ns, end_ns, speed)
    server = LiveServer(
        options,
        topic_types(path).items(),
        playback_range=(start_ns, end_ns),
        listener=control,
    )
    try:
        announce(server)
        while True:
            _wait_for_play(control)
            with control.lock:
                begin = control.start_ns if control.seek_ns is None else control.seek_ns
                control.seek_ns, control.ended = None, False
                control.position_ns = begin
            if play_from(server, control, records(path), begin):
                server.flush_time()
                with control.lock:
                    control.ended, control.playing = True, False
                    control.position_ns = end_ns
                    state = control.state("")
                server.broadcast_playback_state(state)
    finally:
        server.stop()


def _wait_for_play(control: PlaybackControl) -> None:
    while True:
        with control.lock:
            if control.playing or control.seek_ns is not None:
                return
        time.sleep(IDLE_WAIT)


def play_from(
    server: LiveServer,
    control: PlaybackControl,
    messages: Iterable[tuple[str, int, bytes]],
    begin_ns: int,
) -> bool:
    """Log ``messages`` from ``begin_ns`` on, paced; True at the end, False on a seek."""
    anchor: tuple[float, int, float] | None = None  # wall time, bag time, speed of the pacing
    for topic, timestamp, data in messages:
        if timestamp < begin_ns:
            continue
        while True:
            with control.lock:
                if control.seek_ns is not None:
                    return False
                playing, speed, position = control.playing, control.speed, control.position_ns
            if not playing:
                anchor = None
                time.sleep(IDLE_WAIT)
                continue
            if anchor is None or anchor[2] != speed:
                anchor = (time.monotonic(), position, speed)
            if speed == 0.0:
                break
            wait = anchor[0] + (timestamp - anchor[1]) * 1e-9 / speed - time.monotonic()
            if wait <= 0.0:
                break
            time.sleep(min(wait, MAX_SLEEP))
        server.log(topic, data, timestamp)
        server.broadcast_time(timestamp)
        with control.lock:
            control.position_ns = timestamp
    return True
