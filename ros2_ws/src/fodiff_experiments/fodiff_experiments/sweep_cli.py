"""``sweep``: a grid of headless runs of one scenario on Dask, and its tables and figure.

    python scripts/sweep.py static --set spray.gamma=0.4:1.0:0.1 --out out/gamma

Exit codes: 0 every point done, 1 some point failed (the others are stored), 2 a bad
command line or spec (nothing ran), 130 interrupted (what finished is stored: run the same
command again to resume).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from fodiff_core.errors import ParameterError
from fodiff_core.scenario import PRESETS, load_scenario, with_run_options

from fodiff_experiments.engine import default_workers, open_client, run_sweep
from fodiff_experiments.figures import amount_figure, save
from fodiff_experiments.points import Point, make_points
from fodiff_experiments.specs import grid, parse_axis, schema
from fodiff_experiments.store import SweepStore

FIGURE = "amount.png"


def parser() -> argparse.ArgumentParser:
    """The sweep command line."""
    result = argparse.ArgumentParser(
        prog="sweep.py",
        description="Run a scenario headless for every combination of the --set values "
        "(on a local Dask cluster, or an existing one) and write per-point JSON files, "
        "results.csv, summary.csv and amount.png to --out. Points already in --out are "
        "skipped, so an interrupted sweep resumes.",
    )
    result.add_argument(
        "scenario",
        help=f"a preset ({', '.join(sorted(PRESETS))}) or a ros__parameters YAML file",
    )
    result.add_argument(
        "--set",
        dest="axes",
        action="append",
        required=True,
        metavar="KEY=SPEC",
        help="a dotted scenario parameter and its values: a list 0.4,0.6,0.9 or an inclusive "
        "range START:STOP:STEP; several --set make a grid",
    )
    result.add_argument("--out", type=Path, required=True, help="the sweep's output folder")
    result.add_argument(
        "--duration", type=float, help="simulated seconds (default: the scenario's)"
    )
    result.add_argument(
        "--no-control", action="store_true", help="run without the robots' control"
    )
    cluster = result.add_mutually_exclusive_group()
    cluster.add_argument(
        "--workers",
        type=int,
        help=f"worker processes of the local Dask cluster (default: one per CPU, "
        f"{default_workers()} here)",
    )
    cluster.add_argument(
        "--scheduler",
        metavar="tcp://HOST:PORT",
        help="run on the existing Dask cluster of this scheduler instead",
    )
    return result


def plan(options: argparse.Namespace) -> list[Point]:
    """The sweep's points, every one checked as a scenario (raises ParameterError)."""
    scenario = with_run_options(
        load_scenario(options.scenario), duration=options.duration, no_control=options.no_control
    )
    specs = schema()
    return make_points(scenario, grid([parse_axis(text, specs) for text in options.axes]))


def write_outputs(points: Sequence[Point], store: SweepStore) -> list[Path]:
    """The tables and the figure of the stored points; return the files written."""
    results, summary = store.write_tables(points)
    curves = [(point.label(), store.read(point)) for point in points if store.done(point)]
    files = [results, summary]
    if curves:
        files.append(save(amount_figure(curves), store.folder / FIGURE))
    return files


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line ``argv``; return the exit code."""
    options = parser().parse_args(argv)
    if options.workers is not None and options.workers < 1:
        print(f"sweep: --workers = {options.workers} must be at least 1", file=sys.stderr)
        return 2
    try:
        points = plan(options)
    except (ParameterError, FileNotFoundError) as err:
        print(f"sweep: {err}", file=sys.stderr)
        return 2
    store = SweepStore(options.out)
    done = sum(store.done(point) for point in points)
    where = options.scheduler or f"a local cluster of {options.workers or default_workers()}"
    print(
        f"sweep: {len(points)} points, {done} done already, {len(points) - done} to run on "
        f"{where}",
        file=sys.stderr,
    )
    try:
        with open_client(options.workers, options.scheduler) as client:
            outcome = run_sweep(points, store, client, stream=sys.stderr)
    except KeyboardInterrupt:
        print("\nsweep: interrupted; finished points are stored, run again to resume",
              file=sys.stderr)
        return 130
    except OSError as err:  # the scheduler cannot be reached
        print(f"sweep: {err}", file=sys.stderr)
        return 2
    for path in write_outputs(points, store):
        print(path)
    print(
        f"sweep: ran {len(outcome.ran)}, skipped {len(outcome.skipped)} already done, "
        f"{len(outcome.failures)} failed",
        file=sys.stderr,
    )
    return 1 if outcome.failures else 0
