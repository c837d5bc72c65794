"""Tuning by differential evolution on a Dask client, and the robustness perturbations."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from distributed import Client
from fodiff_core.scenario import preset
from fodiff_experiments.engine import open_client
from fodiff_experiments.points import make_point, with_parameters
from fodiff_experiments.robustness import perturbations
from fodiff_experiments.tuning import Knob, TuningProblem, tune


@pytest.fixture(scope="module")
def client() -> Iterator[Client]:
    with open_client(2) as result:
        yield result


def tiny_problem() -> TuningProblem:
    """The static case on a 10x10 grid, 1.4 s, control from 1 s: two spray gains."""
    base = with_parameters(
        preset("static"),
        {"field.nx": 10, "field.ny": 10, "run.duration": 1.4, "spray.capacity": 0.5},
    )
    return TuningProblem(
        base, (Knob("spray.hpr", 0.0, 40.0), Knob("spray.hir", 0.0, 60.0)),
        fixed=(("spray.gamma", 1.0),),
    )


def test_tuning_improves_the_objective_of_its_start(client: Client) -> None:
    problem = tiny_problem()
    result = tune(problem, client, population=6, generations=2, seed=3, start=[0.0, 0.0])
    assert result.evaluations == 6 * 3
    assert result.generations == 2
    assert result.start_objective == problem([0.0, 0.0])  # no spray at all
    assert result.objective < 0.99 * result.start_objective
    assert result.objective == problem([result.parameters["spray.hpr"],
                                        result.parameters["spray.hir"]])
    assert result.parameters["spray.gamma"] == 1.0
    again = tune(problem, client, population=6, generations=2, seed=3, start=[0.0, 0.0])
    assert again.parameters == result.parameters  # a fixed seed repeats the search


def test_perturbations_change_one_thing_each() -> None:
    static, moving = preset("static"), preset("moving")
    labels = [p.label for p in perturbations(static)]
    assert labels == [
        "alpha 0.6", "alpha 0.7", "alpha 0.8", "k x0.5", "k x1.0", "k x2.0",
        "lambda 0.5", "lambda 1.0", "lambda 2.0",
        "source at (0.8, 0.2)", "source at (0.5, 0.5)", "source at (0.25, 0.4)",
    ]
    assert perturbations(static)[5].changes == {"field.k": 0.02}
    centres = [p for p in perturbations(moving) if "centre" in p.label]
    assert [p.changes for p in centres][1] == {"source.cx": 0.5, "source.cy": 0.5}
    for perturbation in perturbations(moving):  # every one is a valid 6 s scenario
        make_point(moving, perturbation.changes)
