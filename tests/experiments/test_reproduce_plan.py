"""The reproduction's plan: its sweeps are valid sweep commands, and the claim checks."""

from __future__ import annotations

import shlex

from fodiff_experiments import sweep_cli
from fodiff_experiments.claims import decreasing, rank
from fodiff_experiments.experiments import ALL
from fodiff_experiments.reproduce import tuning_problems


def test_every_experiment_is_the_sweep_its_command_names() -> None:
    for experiment in ALL:
        arguments = shlex.split(experiment.command())[2:]
        options = sweep_cli.parser().parse_args(arguments)
        assert [point.key for point in sweep_cli.plan(options)] == [
            point.key for _, point in experiment.points()
        ], experiment.name


def test_the_paper_sweeps_cover_the_paper_ranges() -> None:
    values = {e.name: [v for v, _ in e.points()] for e in ALL}
    assert values["beta-static"] == [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
    assert values["hir-static"] == [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0]
    assert values["hir-moving"][-1] == 30.0
    assert values["gamma-moving"][3:] == [0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]


def test_tuning_problems_share_capacity_and_start_at_the_paper_gains() -> None:
    (io_name, io, io_start), (fo_name, fo, fo_start) = tuning_problems("static")
    assert (io_name, fo_name) == ("integer", "fractional")
    assert io.base == fo.base
    assert io.base.spray.capacity == 1.0
    assert io_start == [6.0, 1.0, 10.0, 15.0]
    assert fo_start == [6.0, 1.0, 10.0, 15.0, 0.9, 0.7]
    integer = io.scenario(io_start)
    assert (integer.motion.beta, integer.spray.gamma) == (1.0, 1.0)
    assert fo.scenario(fo_start) == fo.base  # the paper's controller, with the capacity


def test_rank_and_order_checks() -> None:
    ranking = rank({0.9: 2.0, 0.4: 3.0, 0.7: 2.0})
    assert ranking.best == 0.7  # ties go to the lower value
    assert ranking.values == (0.4, 0.7, 0.9)
    assert ranking.measures == (3.0, 2.0, 2.0)
    assert decreasing([3.0, 2.0, 2.0])
    assert not decreasing([3.0, 2.0, 2.1])
    assert decreasing([3.0, 2.0, 2.1], slack=0.06)
