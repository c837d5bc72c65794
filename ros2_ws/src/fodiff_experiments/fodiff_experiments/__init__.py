"""fodiff experiments: parameter sweeps on Dask, their tables and figures, gain tuning and
robustness, and the reproduction of the paper's results. Pure Python on the core, no ROS."""

from fodiff_experiments.engine import SweepOutcome, default_workers, open_client, run_sweep
from fodiff_experiments.errors import SpecError
from fodiff_experiments.metrics import PointSummary, amount_integral, summarise
from fodiff_experiments.points import Point, make_point, make_points, scenario_key
from fodiff_experiments.runner import PointDocument, run_point
from fodiff_experiments.specs import Axis, grid, parse_axis
from fodiff_experiments.store import SweepStore

__all__ = [
    "Axis",
    "Point",
    "PointDocument",
    "PointSummary",
    "SpecError",
    "SweepOutcome",
    "SweepStore",
    "amount_integral",
    "default_workers",
    "grid",
    "make_point",
    "make_points",
    "open_client",
    "parse_axis",
    "run_point",
    "run_sweep",
    "scenario_key",
    "summarise",
]
