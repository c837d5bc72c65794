"""A client of the public Foxglove WebSocket protocol, and a script serving to it.

The client speaks what the Foxglove app speaks (JSON text frames for the server info, the
channel advertisements and subscriptions; binary frames for messages and time), with
``websockets``, so the tests check the protocol on the wire rather than the SDK's own API.
"""

from __future__ import annotations

import asyncio
import json
import queue
import re
import struct
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import websockets
from fodiff_testing.processes import SCRIPTS

SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]  # today's SDK; foxglove_bridge
MESSAGE_DATA = 0x01  # opcode of a binary message frame
TIME = 0x02  # opcode of a binary time frame
_URL = re.compile(r"(ws://\S+)")


@dataclass
class Session:
    """What one client saw: the server info, the channels by topic, the messages and times."""

    subprotocol: str | None = None
    server_info: dict[str, Any] = field(default_factory=dict)
    channels: dict[str, dict[str, Any]] = field(default_factory=dict)
    messages: dict[str, list[tuple[int, bytes]]] = field(default_factory=dict)  # log time, CDR
    times: list[int] = field(default_factory=list)
    subscribed: dict[int, str] = field(default_factory=dict)  # subscription id -> topic
    ended: str = ""  # why the client stopped listening


async def _subscribe(
    socket: Any, session: Session, topics: Sequence[str], subscriptions: dict[int, str]
) -> None:
    """Subscribe to those of ``topics`` advertised and not yet subscribed."""
    entries = []
    for topic in topics:
        if topic in session.channels and topic not in subscriptions.values():
            subscriptions[len(subscriptions) + 1] = topic
            entries.append({"id": len(subscriptions), "channelId": session.channels[topic]["id"]})
    if entries:
        await socket.send(json.dumps({"op": "subscribe", "subscriptions": entries}))


async def _watch(
    url: str, topics: Sequence[str], timeout: float, until: Callable[[Session], bool]
) -> Session:
    session = Session()
    deadline = time.monotonic() + timeout
    subscriptions = session.subscribed
    async with websockets.connect(url, subprotocols=SUBPROTOCOLS) as socket:
        session.subprotocol = socket.subprotocol
        while time.monotonic() < deadline:
            try:
                frame = await asyncio.wait_for(socket.recv(), max(0.0, deadline - time.monotonic()))
            except (TimeoutError, asyncio.TimeoutError, websockets.ConnectionClosed) as err:
                session.ended = repr(err)  # the server stopped (the run is over) or time is up
                break
            if isinstance(frame, str):
                text = json.loads(frame)
                if text["op"] == "serverInfo":
                    session.server_info = text
                elif text["op"] == "advertise":
                    for channel in text["channels"]:
                        session.channels[channel["topic"]] = channel
                    await _subscribe(socket, session, topics, subscriptions)
            elif frame[0] == MESSAGE_DATA:
                subscription, log_time = struct.unpack_from("<IQ", frame, 1)
                topic = subscriptions[subscription]
                session.messages.setdefault(topic, []).append((log_time, bytes(frame[13:])))
            elif frame[0] == TIME:
                session.times.append(struct.unpack_from("<Q", frame, 1)[0])
            if until(session):
                break
    return session


def watch(
    url: str,
    topics: Sequence[str],
    timeout: float,
    until: Callable[[Session], bool] = lambda session: False,
) -> Session:
    """Connect to ``url``, subscribe to ``topics`` once advertised, take frames until
    ``until(session)``, the server closes the connection or ``timeout`` wall seconds pass."""
    return asyncio.run(_watch(url, topics, timeout, until))


class ServingScript:
    """An entry script serving to Foxglove (by default with ``--foxglove --foxglove-port 0``);
    tells its server's URL."""

    def __init__(
        self, script: str, *args: str, serve: Sequence[str] = ("--foxglove", "--foxglove-port", "0")
    ) -> None:
        self.process = subprocess.Popen(
            [sys.executable, str(SCRIPTS / script), *args, *serve],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        self.lines: queue.Queue[str] = queue.Queue()
        self.stderr: list[str] = []
        assert self.process.stderr is not None
        stream = self.process.stderr
        threading.Thread(target=self._read, args=(stream,), daemon=True).start()

    def _read(self, stream: Any) -> None:
        for line in stream:
            self.stderr.append(line)
            self.lines.put(line)

    def url(self, timeout: float) -> str:
        """The server's ``ws://`` URL, from the script's stderr (bounded wait)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                line = self.lines.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                break
            if match := _URL.search(line):
                return match.group(1)
        raise AssertionError(f"no server URL within {timeout} s: {''.join(self.stderr)}")
