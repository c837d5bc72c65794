"""replay --foxglove's playback control: what the app's play, pause, speed and seek do."""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

from fodiff_bringup.foxglove_replay import PlaybackControl, play_from
from foxglove.websocket import PlaybackCommand, PlaybackStatus

START, END = 0, 2_000_000_000


@dataclass
class Request:
    """What the app sends (the SDK's PlaybackControlRequest has these fields)."""

    playback_command: PlaybackCommand
    playback_speed: float = 1.0
    seek_time: int | None = None
    request_id: str = "r"


def test_playback_waits_for_the_first_subscription_then_plays() -> None:
    control = PlaybackControl(START, END, speed=1.0)
    assert not control.playing
    control.on_subscribe(None, SimpleNamespace(topic="/clock"))  # type: ignore[arg-type]
    assert control.playing
    assert control.state("").status == PlaybackStatus.Playing


def test_pause_and_speed_are_taken_and_answered_with_the_new_state() -> None:
    control = PlaybackControl(START, END, speed=1.0)
    control.position_ns = 500_000_000
    state = control.on_playback_control_request(Request(PlaybackCommand.Pause, 4.0))
    assert not control.playing
    assert (state.status, state.current_time, state.playback_speed) == (
        PlaybackStatus.Paused, 500_000_000, 4.0
    )
    assert (state.request_id, state.did_seek) == ("r", False)


def test_a_seek_is_clamped_to_the_bag_and_reported() -> None:
    control = PlaybackControl(START, END, speed=1.0)
    state = control.on_playback_control_request(
        Request(PlaybackCommand.Play, seek_time=END + 10**9)
    )
    assert control.seek_ns == END
    assert (state.status, state.current_time, state.did_seek) == (
        PlaybackStatus.Playing, END, True
    )


def test_play_after_the_end_starts_again_from_the_beginning() -> None:
    control = PlaybackControl(START, END, speed=1.0)
    control.ended, control.position_ns = True, END
    assert control.state("").status == PlaybackStatus.Ended
    state = control.on_playback_control_request(Request(PlaybackCommand.Play))
    assert control.seek_ns == START
    assert (state.status, state.current_time) == (PlaybackStatus.Playing, START)


class Served:
    """Stands in for the LiveServer: keeps what is logged; may seek after some messages."""

    def __init__(self, control: PlaybackControl, seek_after: int | None = None) -> None:
        self.control = control
        self.seek_after = seek_after
        self.logged: list[tuple[str, int]] = []
        self.times: list[int] = []

    def log(self, topic: str, data: bytes, time_ns: int) -> None:
        self.logged.append((topic, time_ns))
        if len(self.logged) == self.seek_after:
            self.control.seek_ns = START

    def broadcast_time(self, time_ns: int) -> None:
        self.times.append(time_ns)


MESSAGES = [("/clock", k * 4_000_000, b"") for k in range(10)]


def test_playing_from_a_time_serves_the_messages_from_there_on_in_order() -> None:
    control = PlaybackControl(START, END, speed=0.0)  # as fast as possible
    control.playing = True
    server = Served(control)
    assert play_from(server, control, MESSAGES, begin_ns=12_000_000)  # type: ignore[arg-type]
    assert [time_ns for _, time_ns in server.logged] == [k * 4_000_000 for k in range(3, 10)]
    assert server.times == [k * 4_000_000 for k in range(3, 10)]
    assert control.position_ns == 36_000_000


def test_a_seek_while_playing_stops_the_pass() -> None:
    control = PlaybackControl(START, END, speed=0.0)
    control.playing = True
    server = Served(control, seek_after=3)
    assert not play_from(server, control, MESSAGES, begin_ns=START)  # type: ignore[arg-type]
    assert len(server.logged) == 3
