"""The numbers do not depend on OpenBLAS's thread count (scripts/env.sh sets one thread)."""

from __future__ import annotations

import os

from fodiff_testing.processes import run_python

# Prints one SHA-256 over every series of a static and a moving run that crosses t_on.
DIGEST_OF_RUNS = """
import hashlib, numpy as np
from fodiff_core import driver
from fodiff_core.scenario import preset, with_run_options
digest = hashlib.sha256()
for name in ("static", "moving"):
    result = driver.run(with_run_options(preset(name), duration=1.2, no_control=False))
    for series in ("amount", "l2_norm_nodal", "peak", "wasted", "positions", "spray_rates"):
        digest.update(np.ascontiguousarray(getattr(result, series)).tobytes())
print(digest.hexdigest())
"""


def test_one_and_two_blas_threads_give_the_same_bytes() -> None:
    digests = []
    for threads in ("1", "2"):
        completed = run_python(DIGEST_OF_RUNS, env={**os.environ, "OPENBLAS_NUM_THREADS": threads})
        assert completed.returncode == 0, completed.stderr
        digests.append(completed.stdout.split()[-1])
    assert len(digests[0]) == 64
    assert digests[0] == digests[1]
