"""The graph split over two hosts (network namespaces joined by a veth pair): field,
coordinator and recorder on one, the actuators on the other, discovery over the veth by
UDP. The numbers equal the headless driver's bit for bit, also with 5% packet loss."""

from __future__ import annotations

import dataclasses
import os
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest
from fodiff_bringup.bag import read_run
from fodiff_core.scenario import scenario_yaml
from fodiff_testing.by_hand import run_graph_by_hand
from fodiff_testing.runs import assert_identical, headless, short

pytestmark = [pytest.mark.ros, pytest.mark.slow]

WAIT = 240.0


@dataclasses.dataclass(frozen=True)
class Hosts:
    """Two network namespaces and the addresses of their ends of the veth."""

    field: str
    robots: str
    field_address: str
    robots_address: str
    field_link: str


def _ip(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(["ip", *args], capture_output=True, text=True, check=False, timeout=30)


@pytest.fixture
def hosts() -> Iterator[Hosts]:
    """Two namespaces made for this test, removed after it (skips where they cannot be)."""
    tag = os.getpid() % 100_000
    field, robots = f"fodiff_f{tag}", f"fodiff_r{tag}"
    subnet = f"10.231.{tag % 250}"
    a, b = f"fdf{tag}", f"fdr{tag}"
    made: list[str] = []
    try:
        for namespace in (field, robots):
            result = _ip("netns", "add", namespace)
            if result.returncode:
                pytest.skip(f"cannot make a network namespace here: {result.stderr.strip()}")
            made.append(namespace)
        steps = [
            ("link", "add", a, "netns", field, "type", "veth", "peer", "name", b, "netns", robots),
            ("-n", field, "addr", "add", f"{subnet}.1/24", "dev", a),
            ("-n", robots, "addr", "add", f"{subnet}.2/24", "dev", b),
            ("-n", field, "link", "set", a, "up"),
            ("-n", robots, "link", "set", b, "up"),
            ("-n", field, "link", "set", "lo", "up"),
            ("-n", robots, "link", "set", "lo", "up"),
        ]
        for step in steps:
            result = _ip(*step)
            if result.returncode:
                pytest.skip(f"cannot link the namespaces: ip {' '.join(step)}: {result.stderr}")
        yield Hosts(field, robots, f"{subnet}.1", f"{subnet}.2", a)
    finally:
        for namespace in made:  # the veth pair goes with them
            _ip("netns", "del", namespace)


def run_on_two_hosts(hosts: Hosts, tmp_path: Path, name: str) -> Path:
    """Run the short static scenario split over the hosts; return the bag recorded."""
    parameters = tmp_path / "scenario.yaml"
    parameters.write_text(scenario_yaml(short("static")), encoding="utf-8")
    bag = tmp_path / name
    env = {
        **os.environ,
        "ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET",
        "FASTDDS_BUILTIN_TRANSPORTS": "UDPv4",  # no shared memory: /dev/shm spans both
    }

    def wrap(kind: str) -> list[str]:
        if kind == "actuator":
            return ["ip", "netns", "exec", hosts.robots, "env",
                    f"ROS_STATIC_PEERS={hosts.field_address}"]
        return ["ip", "netns", "exec", hosts.field, "env",
                f"ROS_STATIC_PEERS={hosts.robots_address}"]

    assert run_graph_by_hand(parameters, bag, wrap=wrap, env=env, timeout=WAIT) == [0] * 7
    return bag


def test_a_graph_over_two_hosts_gives_the_numbers_of_one_process(
    hosts: Hosts, tmp_path: Path
) -> None:
    bag = run_on_two_hosts(hosts, tmp_path, "clean")
    assert_identical(read_run(bag, short("static")), headless("static"))


def test_five_percent_packet_loss_between_the_hosts_changes_no_number(
    hosts: Hosts, tmp_path: Path
) -> None:
    netem = _ip(
        "netns", "exec", hosts.field, "tc", "qdisc", "add", "dev", hosts.field_link,
        "root", "netem", "loss", "5%",
    )
    if netem.returncode:
        pytest.skip(f"no tc netem on this kernel: {netem.stderr.strip()}")
    bag = run_on_two_hosts(hosts, tmp_path, "lossy")
    assert_identical(read_run(bag, short("static")), headless("static"))
