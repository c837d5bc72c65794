"""Sweeps end to end: the command line's files and numbers, resuming, and an external cluster."""

from __future__ import annotations

import csv
import json
import os
import socket
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest
from distributed import Client, LocalCluster
from fodiff_core import driver
from fodiff_core.scenario import preset, with_run_options
from fodiff_experiments import runner, sweep_cli
from fodiff_experiments.engine import run_sweep
from fodiff_experiments.forked import SCHEDULER_OPTIONS
from fodiff_experiments.metrics import summarise
from fodiff_experiments.points import make_points
from fodiff_experiments.store import SweepStore
from fodiff_testing.processes import ROOT, run_script, stop

DURATION = 1.6
GAMMAS = (0.5, 0.9)
PYTHONPATH = os.pathsep.join(
    str(ROOT / "ros2_ws" / "src" / name) for name in ("fodiff_core", "fodiff_experiments")
)


def sweep_points() -> list[Any]:
    scenario = with_run_options(preset("static"), duration=DURATION)
    return make_points(scenario, [{"spray.gamma": gamma} for gamma in GAMMAS])


def point_documents(folder: Path) -> dict[float, dict[str, Any]]:
    """The point JSON files of a sweep folder by their gamma."""
    documents = [json.loads(p.read_text()) for p in sorted((folder / "points").glob("*.json"))]
    return {document["parameters"]["spray.gamma"]: document for document in documents}


def test_two_point_sweep_writes_every_file_with_the_driver_numbers(tmp_path: Path) -> None:
    out = tmp_path / "gamma"
    spec = f"spray.gamma={','.join(map(str, GAMMAS))}"
    done = run_script("sweep.py", "static", "--set", spec, "--out", str(out),
                      "--duration", str(DURATION), "--workers", "2")
    assert done.returncode == 0, done.stderr
    assert "ran 2, skipped 0 already done, 0 failed" in done.stderr
    documents = point_documents(out)
    assert sorted(documents) == list(GAMMAS)
    with (out / "summary.csv").open() as stream:
        summary = {float(row["spray.gamma"]): row for row in csv.DictReader(stream)}
    with (out / "results.csv").open() as stream:
        rows = list(csv.DictReader(stream))
    assert (out / "amount.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for gamma in GAMMAS:
        scenario = with_run_options(preset("static"), duration=DURATION)
        scenario = scenario.from_parameters({**scenario.to_parameters(), "spray.gamma": gamma})
        result = driver.run(scenario)
        document = documents[gamma]
        assert document["scenario"] == "static"
        assert document["control"] is True
        assert document["samples"] == json.loads(json.dumps(result.samples(0.2)))
        assert document["summary"] == summarise(result)
        assert float(summary[gamma]["amount_integral"]) == summarise(result)["amount_integral"]
        assert float(summary[gamma]["final_amount"]) == float(result.amount[-1])
        mine = [row for row in rows if float(row["spray.gamma"]) == gamma]
        assert [float(row["t"]) for row in mine] == [s["t"] for s in result.samples(0.2)]
        assert [float(row["amount"]) for row in mine] == [
            s["amount"] for s in result.samples(0.2)
        ]


def test_resumed_sweep_runs_only_the_missing_points(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    runs: list[float] = []
    real_run = driver.run

    def counted(scenario: Any, *args: Any, **kwargs: Any) -> Any:
        runs.append(scenario.spray.gamma)
        return real_run(scenario, *args, **kwargs)

    monkeypatch.setattr(runner.driver, "run", counted)  # the workers are threads of this process
    points = sweep_points()
    store = SweepStore(tmp_path / "sweep")
    with threaded_client() as client:
        first = run_sweep(points[:1], store, client)  # as if stopped after one point
        kept = store.path(points[0].key).stat().st_mtime_ns
        again = run_sweep(points, store, client)
        last = run_sweep(points, store, client)
    assert runs == [GAMMAS[0], GAMMAS[1]]
    assert [len(first.ran), len(again.ran), len(again.skipped), len(last.ran)] == [1, 1, 1, 0]
    assert store.path(points[0].key).stat().st_mtime_ns == kept


@contextmanager
def threaded_client(workers: int | None = None, scheduler: str | None = None) -> Iterator[Client]:
    """A cluster of threads in this process, so the tests' monkeypatches reach the runs."""
    with (
        LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                     dashboard_address=None, scheduler_kwargs=SCHEDULER_OPTIONS) as cluster,
        Client(cluster) as client,
    ):
        yield client


def test_a_failed_point_is_reported_with_its_parameters_and_the_others_go_on(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    real_run = driver.run

    def failing(scenario: Any, *args: Any, **kwargs: Any) -> Any:
        if scenario.spray.gamma == 0.5:
            raise FloatingPointError("the field diverged")
        return real_run(scenario, *args, **kwargs)

    monkeypatch.setattr(runner.driver, "run", failing)
    monkeypatch.setattr(sweep_cli, "open_client", threaded_client)
    out = tmp_path / "sweep"
    code = sweep_cli.main(["static", "--set", "spray.gamma=0.5,0.9", "--out", str(out),
                           "--duration", str(DURATION)])
    assert code == 1
    error = capsys.readouterr().err
    assert "point spray.gamma=0.5 failed: FloatingPointError: the field diverged" in error
    assert "ran 1, skipped 0 already done, 1 failed" in error
    assert sorted(point_documents(out)) == [0.9]
    with (out / "summary.csv").open() as stream:
        assert [row["spray.gamma"] for row in csv.DictReader(stream)] == ["0.9"]


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("spray.gama=0.5", "unknown parameter 'spray.gama'; nearest known: spray.gamma"),
        ("spray.gamma=", "empty spec"),
        ("spray.gamma=0.9:0.4:0.1", "goes the other way (empty range)"),
        ("spray.gamma=0.5,high", "spray.gamma = 'high' has type str; expected float"),
        ("spray.gamma=0.4,1.5", "spray.gamma = 1.5 is outside the allowed range (0.0, 1.0]"),
    ],
    ids=["unknown-key", "empty", "wrong-sign-step", "wrong-type", "out-of-range"],
)
def test_bad_spec_stops_the_command_line_before_any_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], spec: str, message: str
) -> None:
    out = tmp_path / "never"
    code = sweep_cli.main(["static", "--set", "spray.hir=5,10", "--set", spec, "--out", str(out)])
    error = capsys.readouterr().err
    assert code == 2
    assert message in error
    assert error.count("\n") == 1
    assert error.startswith("sweep: ")
    assert not out.exists()


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


@pytest.fixture
def dask_cluster(tmp_path: Path) -> Iterator[str]:
    """A ``dask scheduler`` and two ``dask worker`` processes on free ports, ended by PID."""
    path = os.environ.get("PYTHONPATH", "")
    env = {**os.environ, "PYTHONPATH": f"{PYTHONPATH}{os.pathsep}{path}"}
    address = f"tcp://127.0.0.1:{free_port()}"
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    started = [subprocess.Popen(
        [*dask, "--host", "127.0.0.1", "--port", address.rsplit(":", 1)[1],
         "--dashboard-address", f"127.0.0.1:{free_port()}"],
        env=env, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )]
    try:
        for _ in range(2):
            started.append(subprocess.Popen(
                [sys.executable, "-m", "distributed.cli.dask_worker", address, "--host",
                 "127.0.0.1", "--nthreads", "1", "--no-nanny", "--no-dashboard",
                 "--local-directory", str(tmp_path)],
                env=env, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            ))
        with Client(address, timeout=60) as client:
            client.wait_for_workers(2, timeout=60)
        yield address
    finally:
        for process in reversed(started):
            stop(process)


def test_sweep_on_an_external_cluster_equals_the_local_default(
    tmp_path: Path, dask_cluster: str
) -> None:
    arguments = ["static", "--set", "spray.gamma=0.5,0.9", "--duration", str(DURATION)]
    remote = run_script("sweep.py", *arguments, "--out", str(tmp_path / "remote"),
                        "--scheduler", dask_cluster)
    assert remote.returncode == 0, remote.stderr
    assert sweep_cli.main([*arguments, "--out", str(tmp_path / "local")]) == 0
    assert point_documents(tmp_path / "remote") == point_documents(tmp_path / "local")
    assert len(point_documents(tmp_path / "local")) == 2
