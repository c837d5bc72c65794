"""Bags cut short by a crash: read their complete MCAP chunks, and write them as a whole bag.

The recorder closes an MCAP chunk every ``CHUNK_SECONDS`` of simulated time and flushes it to
the file, so a recorder killed without warning (SIGKILL, power loss) leaves every chunk but
the open one readable. Such a bag has no metadata.yaml and no MCAP summary, which rosbags'
reader needs; the ``mcap`` package's stream reader reads it record by record up to where the
file was cut. ``repair`` (scripts/bag_repair.py) writes what it holds as a finished bag,
like ``ros2 bag reindex``.
"""

from __future__ import annotations

import struct
import sys
from dataclasses import dataclass, field
from pathlib import Path

from fodiff_ros.wire import fodiff_typestore
from mcap.exceptions import McapError
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader
from rosbags.rosbag2 import StoragePlugin, Writer

# Simulated seconds per MCAP chunk: a crash loses the open chunk, at most this much.
CHUNK_SECONDS = 0.25
OFFERED_QOS = "offered_qos_profiles"


@dataclass
class Recovered:
    """What the complete records of a cut bag hold."""

    topics: dict[int, tuple[str, str, str]] = field(default_factory=dict)  # id -> topic, type, qos
    records: list[tuple[str, int, bytes]] = field(default_factory=list)  # topic, time, bytes
    cut: bool = True  # the file ends before its footer

    @property
    def last_time(self) -> float:
        """Simulated seconds of the last message recovered (0 if none)."""
        return max((timestamp for _, timestamp, _ in self.records), default=0) * 1e-9

    def summary(self, path: Path) -> str:
        """One line for a human: how much was recovered."""
        return (
            f"{path} was not finished (a crash?): recovered {len(self.records)} messages of "
            f"the complete chunks, up to t = {self.last_time:.3f} s"
        )


def mcap_file(path: str | Path) -> Path:
    """The .mcap file of a bag folder (or ``path`` itself if it is one).

    Raises:
        FileNotFoundError: the folder holds no .mcap file.
    """
    target = Path(path)
    if target.is_file():
        return target
    files = sorted(target.glob("*.mcap"))
    if not files:
        raise FileNotFoundError(f"{target}: no .mcap file in the bag")
    return files[0]


def finished(path: str | Path) -> bool:
    """Whether the bag folder was closed by its writer (metadata.yaml exists)."""
    target = Path(path)
    return target.is_file() or (target / "metadata.yaml").exists()


def recover(path: str | Path) -> Recovered:
    """Every message of the bag's complete records, read in file order up to the cut."""
    result = Recovered()
    schemas: dict[int, str] = {}
    with mcap_file(path).open("rb") as stream:
        try:
            for record in StreamReader(stream).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record.name
                elif isinstance(record, Channel):
                    qos = record.metadata.get(OFFERED_QOS, "")
                    result.topics[record.id] = (record.topic, schemas[record.schema_id], qos)
                elif isinstance(record, Message):
                    topic = result.topics[record.channel_id][0]
                    result.records.append((topic, record.log_time, bytes(record.data)))
            result.cut = False
        except (McapError, struct.error, ValueError, KeyError):
            pass  # the file ends here: the records read so far are whole
    return result


def warn_recovered(recovered: Recovered, path: Path, tool: str) -> None:
    """Tell the user on stderr how much of a cut bag was recovered."""
    print(f"{tool}: {recovered.summary(path)}", file=sys.stderr)


def repair(path: str | Path, out: str | Path) -> Recovered:
    """Write the complete records of the bag at ``path`` as a new, finished bag at ``out``.

    Raises:
        FileExistsError: ``out`` exists (a bag is never overwritten).
        FileNotFoundError: ``path`` holds no .mcap file.
    """
    target = Path(out)
    if target.exists():
        raise FileExistsError(f"{target} exists already; not overwriting it")
    recovered = recover(path)
    typestore = fodiff_typestore()
    with Writer(target, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        connections = {
            topic: writer.add_connection(topic, kind, typestore=typestore)
            for topic, kind, _ in recovered.topics.values()
        }
        for topic, timestamp, data in recovered.records:
            writer.write(connections[topic], timestamp, data)
    return recovered


def main(argv: list[str] | None = None) -> int:
    """``bag_repair BAG OUT``: the exit code (0 written, 2 bad arguments)."""
    import argparse  # noqa: PLC0415

    parser = argparse.ArgumentParser(
        prog="bag_repair.py",
        description="Write the complete chunks of a bag cut short by a crash as a new, "
        "finished MCAP bag (like ros2 bag reindex).",
    )
    parser.add_argument("bag", type=Path, help="the bag folder (or its .mcap file)")
    parser.add_argument("out", type=Path, help="the new bag folder (must not exist)")
    options = parser.parse_args(argv)
    try:
        recovered = repair(options.bag, options.out)
    except (FileExistsError, FileNotFoundError) as err:
        print(f"bag_repair: {err}", file=sys.stderr)
        return 2
    state = recovered.summary(options.bag) if recovered.cut else f"{options.bag} was whole"
    print(f"bag_repair: {state}; wrote {options.out}", file=sys.stderr)
    return 0
