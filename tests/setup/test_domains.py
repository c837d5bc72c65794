"""fodiff_testing.domains: no two live holders on the machine share a ROS domain id."""

from __future__ import annotations

import contextlib
import subprocess
import sys
import time
from pathlib import Path

import pytest
from fodiff_testing.domains import DomainsExhaustedError, reserved_domain
from fodiff_testing.processes import Lines

IDS = range(40, 43)

# Holds one id of IDS (lock files in the folder argv[1]) and prints it, until killed.
HOLDER = (
    "import sys, time\n"
    "from pathlib import Path\n"
    "from fodiff_testing.domains import reserved_domain\n"
    "with reserved_domain(Path(sys.argv[1]), range(40, 43)) as domain:\n"
    "    print(domain, flush=True)\n"
    "    time.sleep(120)\n"
)


def test_holders_never_share_an_id(tmp_path: Path) -> None:
    with contextlib.ExitStack() as stack:
        held = [stack.enter_context(reserved_domain(tmp_path, IDS)) for _ in IDS]
        assert sorted(held) == list(IDS)


def test_a_released_id_is_handed_out_again(tmp_path: Path) -> None:
    with reserved_domain(tmp_path, IDS) as first, reserved_domain(tmp_path, IDS) as second:
        pass
    with contextlib.ExitStack() as stack:
        again = {stack.enter_context(reserved_domain(tmp_path, IDS)) for _ in IDS}
    assert {first, second} <= again


def test_ids_are_handed_out_in_turn_not_the_last_released_again(tmp_path: Path) -> None:
    # a test's leftover participants on its old domain never meet the very next test
    with reserved_domain(tmp_path, IDS) as first:
        pass
    with reserved_domain(tmp_path, IDS) as second:
        assert second != first


def test_all_ids_held_is_a_clear_error_after_the_timeout(tmp_path: Path) -> None:
    with contextlib.ExitStack() as stack:
        for _ in IDS:
            stack.enter_context(reserved_domain(tmp_path, IDS))
        started = time.monotonic()
        with (
            pytest.raises(DomainsExhaustedError, match=r"all 3 ROS domain ids 40\.\.42 stayed"),
            reserved_domain(tmp_path, IDS, timeout=0.3),
        ):
            pass
        assert time.monotonic() - started >= 0.3


def test_a_wait_for_an_id_ends_when_one_is_released(tmp_path: Path) -> None:
    with contextlib.ExitStack() as stack:
        held = [stack.enter_context(reserved_domain(tmp_path, IDS)) for _ in IDS[:-1]]
        with reserved_domain(tmp_path, IDS) as last:
            pass
        with reserved_domain(tmp_path, IDS, timeout=5.0) as domain:
            assert domain == last
            assert domain not in held


def test_another_process_holds_its_id_until_it_dies(tmp_path: Path) -> None:
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLDER, str(tmp_path)],
        stdout=subprocess.PIPE,
        text=True,
        cwd=Path(__file__).resolve().parents[1],  # tests/: fodiff_testing importable
    )
    try:
        assert holder.stdout is not None
        line = Lines(holder.stdout).until(lambda _: True, timeout=30.0)
        assert line is not None, "the holder printed no id"
        theirs = int(line)
        with contextlib.ExitStack() as stack:
            ours = {stack.enter_context(reserved_domain(tmp_path, IDS)) for _ in IDS[:-1]}
        assert theirs in IDS
        assert theirs not in ours
    finally:
        holder.kill()  # as a crash would: no cleanup of its own
        holder.wait(timeout=10.0)
    with contextlib.ExitStack() as stack:
        assert {stack.enter_context(reserved_domain(tmp_path, IDS)) for _ in IDS} == set(IDS)
