"""The regression fixture of the headless core: small results of today's runs, stored once.

Made on commit b8a9973 (before the speed work of issue 13) with::

    source scripts/env.sh && python tests/core/driver/regression_fixture.py

which writes ``tests/core/driver/data/regression_b8a9973.json``; the test in
``test_driver_regression.py`` compares the current code with it. Rewrite it only when a
change of the numbers is intended, and say so in the commit.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
from fodiff_core.driver import RunResult, run
from fodiff_core.scenario import PRESETS

FIXTURE = Path(__file__).parent / "data" / "regression_b8a9973.json"
RUNS = ("static", "moving", "static_uncontrolled")
DURATION = 6.0
EVERY = 0.2
SERIES = ("amount", "l2_norm_nodal", "l2_norm", "peak", "wasted")


def summary(result: RunResult) -> dict[str, Any]:
    """Series every ``EVERY`` s, final robot states, total sprayed of one run (JSON-ready)."""
    stride = round(EVERY / result.scenario.field.dt)
    dt = result.scenario.field.dt
    applied = result.spray_rates[:-1]  # the last row is never applied
    return {
        "t": result.t[::stride].tolist(),
        **{name: getattr(result, name)[::stride].tolist() for name in SERIES},
        "final_positions": result.positions[-1].tolist(),
        "final_centroids": result.centroids[-1].tolist(),
        "sprayed": (-dt * np.sum(applied, axis=0)).tolist(),
    }


def compute() -> dict[str, dict[str, Any]]:
    """The summaries of ``RUNS``, 6 s each, with today's code."""
    return {name: summary(run(PRESETS[name], DURATION)) for name in RUNS}


def main() -> None:
    """Write the fixture; refuses to overwrite it."""
    with FIXTURE.open("x", encoding="utf-8") as stream:
        json.dump(compute(), stream, indent=1)
        stream.write("\n")
    sys.stdout.write(f"wrote {FIXTURE}\n")


if __name__ == "__main__":
    main()
