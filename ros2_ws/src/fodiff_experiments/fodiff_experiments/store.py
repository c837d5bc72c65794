"""A sweep's output folder: one JSON file per point, and the tables made from them.

``DIR/points/<key>.json`` holds a point's document; a point whose file exists is done, so
running the same sweep again runs only the rest (a sweep stopped by Ctrl-C resumes). Each
file is written to a temporary name and renamed, so an interrupted write leaves no half
file. ``results.csv`` and ``summary.csv`` are made from the files of the sweep's points
and rewritten at the end of every run of the sweep.
"""

from __future__ import annotations

import csv
import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import cast

from fodiff_experiments.metrics import PointSummary
from fodiff_experiments.points import Point
from fodiff_experiments.runner import PointDocument, is_document

SAMPLE_COLUMNS = ("t", "amount", "l2_norm_nodal", "l2_norm", "wasted")
SUMMARY_COLUMNS = tuple(PointSummary.__annotations__)


class SweepStore:
    """The output folder of one sweep."""

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)
        self.points = self.folder / "points"

    def path(self, key: str) -> Path:
        """The JSON file of the point with ``key``."""
        return self.points / f"{key}.json"

    def done(self, point: Point) -> bool:
        """Whether ``point``'s result is already stored."""
        return self.path(point.key).is_file()

    def write(self, document: PointDocument) -> Path:
        """Store a point's document atomically; refuse to replace an existing one.

        Raises:
            FileExistsError: the point is stored already.
        """
        self.points.mkdir(parents=True, exist_ok=True)
        target = self.path(document["key"])
        if target.exists():
            raise FileExistsError(f"{target} exists already; not overwriting it")
        partial = target.with_suffix(f".{os.getpid()}.part")
        with partial.open("w", encoding="utf-8") as stream:
            json.dump(document, stream, indent=2)
            stream.write("\n")
        os.replace(partial, target)
        return target

    def read(self, point: Point) -> PointDocument:
        """The stored document of ``point``.

        Raises:
            ValueError: the file is not a point document, or belongs to another point.
        """
        path = self.path(point.key)
        document = json.loads(path.read_text(encoding="utf-8"))
        if not is_document(document) or document["key"] != point.key:
            raise ValueError(f"{path} is not the result of point {point.label()}")
        return cast(PointDocument, document)

    def write_tables(self, points: Sequence[Point]) -> tuple[Path, Path]:
        """Write results.csv and summary.csv for the stored ones of ``points``, in order."""
        documents = [self.read(point) for point in points if self.done(point)]
        names = list(dict.fromkeys(name for point in points for name, _ in point.parameters))
        self.folder.mkdir(parents=True, exist_ok=True)
        results, summary = self.folder / "results.csv", self.folder / "summary.csv"
        with results.open("w", newline="", encoding="utf-8") as stream:
            writer = csv.writer(stream)
            writer.writerow(["key", *names, *SAMPLE_COLUMNS])
            for document in documents:
                head = [document["key"], *(document["parameters"].get(n) for n in names)]
                for sample in document["samples"]:
                    row = cast(Mapping[str, object], sample)
                    writer.writerow([*head, *(row[column] for column in SAMPLE_COLUMNS)])
        with summary.open("w", newline="", encoding="utf-8") as stream:
            writer = csv.writer(stream)
            writer.writerow(["key", *names, *SUMMARY_COLUMNS])
            for document in documents:
                head = [document["key"], *(document["parameters"].get(n) for n in names)]
                summary_row = cast(Mapping[str, object], document["summary"])
                writer.writerow([*head, *(summary_row[c] for c in SUMMARY_COLUMNS)])
        return results, summary
