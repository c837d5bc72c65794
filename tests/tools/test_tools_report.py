"""report: the paper's table and figures from a bag and its summary JSON."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest
from fodiff_bringup.report import main as report
from fodiff_bringup.report_inputs import stored_scenario
from fodiff_core.driver import paper_table
from tools_support import Recorded

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
MIN_PNG_BYTES = 10_000  # a blank 768x504 PNG is about 3 KB; the plots are tens of KB


def read_csv(path: Path) -> list[list[str]]:
    with path.open(encoding="utf-8", newline="") as stream:
        return list(csv.reader(stream))


def test_bag_stores_the_scenario_it_was_recorded_with(recorded: Recorded) -> None:
    assert stored_scenario(recorded.bag) == recorded.scenario


def test_report_table_equals_the_runs_paper_table(
    recorded: Recorded, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "report"
    code = report(
        [str(recorded.bag), str(recorded.summary), "--out", str(out), "--labels", "bag", "json"]
    )
    assert code == 0, capsys.readouterr().err
    rows = read_csv(out / "table.csv")
    assert rows[0] == ["Time (s)", "bag amount", "bag norm", "json amount", "json norm"]
    expected = paper_table(recorded.result)
    assert [row.t for row in expected] == [1.0, 2.0]  # tools_support.RECORDED_DURATION
    assert len(rows) == 1 + len(expected)
    for row, reference in zip(rows[1:], expected, strict=True):
        values = [float(value) for value in row]
        assert values == [reference.t, *[reference.amount, reference.l2_norm_nodal] * 2]
    markdown = (out / "table.md").read_text(encoding="utf-8")
    assert f"| 2.0 | {expected[1].amount:.6f} | {expected[1].l2_norm_nodal:.6f} |" in markdown
    printed = capsys.readouterr().out
    assert f"{expected[0].amount:.6f}" in printed
    for name in ("amount.png", "l2_norm_nodal.png", "coverage_bag.png"):
        data = (out / name).read_bytes()
        assert data.startswith(PNG_MAGIC), name
        assert len(data) > MIN_PNG_BYTES, name


def test_report_refuses_to_overwrite_unless_forced(
    recorded: Recorded, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "report"
    arguments = [str(recorded.summary), "--out", str(out)]
    assert report(arguments) == 0
    table = out / "table.csv"
    table.write_text("mine\n", encoding="utf-8")
    (out / "amount.png").unlink()  # one output missing, another present: still nothing written
    capsys.readouterr()
    assert report(arguments) == 2
    error = capsys.readouterr().err
    assert "refusing to overwrite" in error
    assert str(table) in error
    assert table.read_text(encoding="utf-8") == "mine\n"
    assert not (out / "amount.png").exists()
    assert report([*arguments, "--force"]) == 0
    assert read_csv(table)[0][0] == "Time (s)"
    assert (out / "amount.png").exists()


def test_report_reads_a_bag_without_stored_scenario_as_the_given_one(
    recorded: Recorded, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bag = tmp_path / "old_bag"
    bag.mkdir()
    for source in recorded.bag.iterdir():
        text_or_bytes = source.read_bytes()
        if source.name == "metadata.yaml":
            lines = text_or_bytes.decode("utf-8").splitlines(keepends=True)
            text_or_bytes = "".join(_without_custom_data(lines)).encode("utf-8")
        (bag / source.name).write_bytes(text_or_bytes)
    assert stored_scenario(bag) is None
    out = tmp_path / "report"
    assert report([str(bag), "--out", str(out), "--scenario", "static"]) == 0
    assert "stores no scenario" in capsys.readouterr().err
    rows = read_csv(out / "table.csv")
    expected = paper_table(recorded.result)
    assert [float(row[1]) for row in rows[1:]] == [row.amount for row in expected]


def _without_custom_data(lines: list[str]) -> list[str]:
    """metadata.yaml lines with the custom_data mapping replaced by null (an older bag)."""
    result: list[str] = []
    skipping = False
    for line in lines:
        if line.startswith("  custom_data:"):
            result.append("  custom_data: null\n")
            skipping = True
            continue
        if skipping and line.startswith("    "):
            continue
        skipping = False
        result.append(line)
    return result
