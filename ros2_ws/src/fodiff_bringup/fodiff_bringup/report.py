"""``report``: bags and summary JSON files -> the paper's table and figures.

The table has the layout of the paper's Tables 1-2 (t = 1..T s; amount and state L2 norm
``l2_norm_nodal`` of every input side by side); it is printed and written as ``table.csv``
(full float precision, so the numbers read back exactly) and ``table.md``. Figures (PNG):
``amount.png`` and ``l2_norm_nodal.png`` for all inputs (Figs. 6/10), and for each bag
``coverage_<label>.png`` (Fig. 3). Existing files are never overwritten without ``--force``;
that is checked for every output before anything is written.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import io
import re
import sys
from collections.abc import Sequence
from pathlib import Path

from fodiff_core.errors import FodiffError
from rosbags.rosbag2 import ReaderError

from fodiff_bringup.report_inputs import ReportError, Series, load_input

EXIT_OK = 0
EXIT_ERROR = 2
TABLE_CSV = "table.csv"
TABLE_MD = "table.md"
_TIME_KEY_DIGITS = 6  # table rows of different inputs match when t agrees to 1 us


def unique_labels(series: Sequence[Series]) -> list[Series]:
    """``series`` with repeated labels made unique by the input's file name."""
    counts: dict[str, int] = {}
    for item in series:
        counts[item.label] = counts.get(item.label, 0) + 1
    return [
        _relabel(item, f"{item.label} [{item.source.name}]") if counts[item.label] > 1 else item
        for item in series
    ]


def _relabel(item: Series, label: str) -> Series:
    return dataclasses.replace(item, label=label)


def table_rows(series: Sequence[Series]) -> list[tuple[float, list[tuple[float, float] | None]]]:
    """Rows (t, per input (amount, l2_norm_nodal) or None) at every table time of any input."""
    by_input = [
        {round(t, _TIME_KEY_DIGITS): (amount, norm) for t, amount, norm in item.table}
        for item in series
    ]
    times = sorted({t for rows in by_input for t in rows})
    return [(t, [rows.get(t) for rows in by_input]) for t in times]


def table_header(series: Sequence[Series]) -> list[str]:
    """Column names: time, then amount and norm of each input."""
    columns = ["Time (s)"]
    for item in series:
        columns += [f"{item.label} amount", f"{item.label} norm"]
    return columns


def table_csv(series: Sequence[Series]) -> str:
    """The table as CSV, floats written with ``repr`` (they read back exactly)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(table_header(series))
    for t, cells in table_rows(series):
        row = [repr(t)]
        for cell in cells:
            row += ["", ""] if cell is None else [repr(cell[0]), repr(cell[1])]
        writer.writerow(row)
    return out.getvalue()


def _fixed(cells: list[tuple[float, float] | None]) -> list[str]:
    values: list[str] = []
    for cell in cells:
        values += ["", ""] if cell is None else [f"{cell[0]:.6f}", f"{cell[1]:.6f}"]
    return values


def table_markdown(series: Sequence[Series]) -> str:
    """The table as Markdown (six decimals, like the paper), with a list of the inputs."""
    header = table_header(series)
    lines = [
        "| " + " | ".join(header) + " |",
        "|" + "|".join("---:" for _ in header) + "|",
    ]
    lines += [
        "| " + " | ".join([f"{t:.1f}", *_fixed(cells)]) + " |" for t, cells in table_rows(series)
    ]
    lines += [""] + [
        f"- {item.label}: {item.source} (scenario {item.scenario_name!r}, control "
        f"{'on' if item.control else 'off'})"
        for item in series
    ]
    return "\n".join(lines) + "\n"


def table_text(series: Sequence[Series]) -> str:
    """The table as fixed-width text for the terminal."""
    header = table_header(series)
    widths = [max(12, len(name)) for name in header[1:]]
    names = zip(header[1:], widths, strict=True)
    lines = [f"{header[0]:>8}  " + "  ".join(f"{name:>{w}}" for name, w in names)]
    for t, cells in table_rows(series):
        values = zip(_fixed(cells), widths, strict=True)
        lines.append(f"{t:8.1f}  " + "  ".join(f"{value:>{w}}" for value, w in values))
    return "\n".join(lines)


def _slug(label: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", label).strip("_") or "input"


def output_paths(out: Path, series: Sequence[Series]) -> dict[str, Path]:
    """Every file the report writes, by role."""
    paths = {
        "csv": out / TABLE_CSV,
        "md": out / TABLE_MD,
        "amount": out / "amount.png",
        "l2_norm_nodal": out / "l2_norm_nodal.png",
    }
    for index, item in enumerate(series):
        if item.final is not None:
            name = f"coverage_{_slug(item.label)}.png"
            if any(path.name == name for path in paths.values()):
                name = f"coverage_{_slug(item.label)}_{index}.png"
            paths[f"coverage:{index}"] = out / name
    return paths


def write_report(series: Sequence[Series], out: Path, *, force: bool = False) -> dict[str, Path]:
    """Write the table files and the figures to ``out``; return the paths written.

    Raises:
        ReportError: an output file exists already and ``force`` is False (nothing written).
    """
    from fodiff_bringup import report_figures as figures  # noqa: PLC0415  (matplotlib is slow)

    paths = output_paths(out, series)
    existing = [str(path) for path in paths.values() if path.exists()]
    if existing and not force:
        raise ReportError(
            f"refusing to overwrite {', '.join(existing)} (pass --force to replace them)"
        )
    out.mkdir(parents=True, exist_ok=True)
    mode = "w" if force else "x"
    with paths["csv"].open(mode, encoding="utf-8", newline="") as stream:
        stream.write(table_csv(series))
    with paths["md"].open(mode, encoding="utf-8") as stream:
        stream.write(table_markdown(series))
    for metric in figures.METRICS:
        figures.save(figures.metric_figure(series, metric), paths[metric], overwrite=force)
    for index, item in enumerate(series):
        if f"coverage:{index}" in paths:
            figures.save(figures.coverage_figure(item), paths[f"coverage:{index}"], overwrite=force)
    return paths


def parser() -> argparse.ArgumentParser:
    """The report command line."""
    result = argparse.ArgumentParser(
        prog="report.py",
        description="Turn fodiff bags and summary JSON files into the paper's table "
        "(Tables 1-2 layout, printed and written as CSV and Markdown) and figures (PNG).",
    )
    result.add_argument(
        "inputs", nargs="+", type=Path, metavar="BAG_OR_JSON",
        help="bag folders and summary JSON files (run_system --bag / --summary-json)",
    )
    result.add_argument("--out", type=Path, required=True, help="folder for the table and figures")
    result.add_argument("--force", action="store_true", help="replace existing output files")
    result.add_argument(
        "--labels", nargs="+", metavar="L", help="one label per input (default: scenario names)"
    )
    result.add_argument(
        "--scenario",
        default="static",
        help="scenario (preset or parameter file) of bags that do not store theirs "
        "(default: static)",
    )
    return result


def main(argv: Sequence[str] | None = None) -> int:
    """Run the report command line ``argv``; return the exit code."""
    options = parser().parse_args(sys.argv[1:] if argv is None else argv)
    if options.labels is not None and len(options.labels) != len(options.inputs):
        print(
            f"report: {len(options.labels)} labels for {len(options.inputs)} inputs",
            file=sys.stderr,
        )
        return EXIT_ERROR
    try:
        series = [load_input(path, options.scenario) for path in options.inputs]
        if options.labels is not None:
            series = [
                _relabel(item, label)
                for item, label in zip(series, options.labels, strict=True)
            ]
        series = unique_labels(series)
        paths = write_report(series, options.out, force=options.force)
    except (FodiffError, ReaderError, FileNotFoundError) as err:
        print(f"report: {err}", file=sys.stderr)
        return EXIT_ERROR
    print(table_text(series))
    for path in paths.values():
        print(f"report: wrote {path}", file=sys.stderr)
    return EXIT_OK
