"""A lost robot that rejoins: back at its start position with fresh memory, checked args."""

import dataclasses

import numpy as np
import pytest
from fodiff_core.driver import run
from fodiff_core.errors import ParameterError
from fodiff_core.scenario import PRESETS
from fodiff_core.system import ActuatorStep, RejoinedActuator, RejoinWatch, rejoin_step

STATIC = PRESETS["static"]


def test_rejoined_robot_starts_from_its_start_position_and_is_missing_in_between():
    lossy = run(STATIC, duration=2.0, lost={2: 300})
    rejoined = run(STATIC, duration=2.0, lost={2: 300}, rejoined={2: 350})
    assert np.array_equal(rejoined.amount[:351], lossy.amount[:351])  # same until it sprays
    assert np.isnan(rejoined.positions[300:350, 2]).all()
    assert np.array_equal(rejoined.positions[350, 2], STATIC.robots.positions()[2])
    assert not np.isnan(rejoined.spray_rates[350:, 2]).any()
    assert not np.array_equal(rejoined.amount[352:], lossy.amount[352:])


def test_rejoined_actuator_runs_a_fresh_robot_on_the_graphs_step_numbers():
    fresh, late = ActuatorStep(STATIC, 1), RejoinedActuator(STATIC, 1, 400)
    assert (late.step, late.state().step) == (400, 400)
    assert late.state().position == fresh.state().position
    for k in range(5):
        centroid, mass, mean = (0.3 + 0.01 * k, 0.6), 0.2, 0.05 * k
        expected = fresh.control(k, centroid, mass, mean)
        command = late.control(400 + k, centroid, mass, mean)
        assert (command.step, command.rate, command.position) == (
            400 + k, expected.rate, expected.position,
        )
        assert late.advance() == dataclasses.replace(fresh.advance(), step=401 + k)


def test_a_robot_that_died_after_its_state_keeps_its_cell_at_its_loss_step():
    early = run(STATIC, duration=1.6, lost={2: 300})
    late = run(STATIC, duration=1.6, lost={2: 300}, lost_states={2: 301})
    assert np.isnan(late.positions[300:, 2]).all()  # no spray from step 300 on either way
    assert np.isnan(early.centroids[300, 2]).all()
    assert not np.isnan(late.centroids[300, 2]).any()  # but it still had a cell at step 300
    assert np.isnan(late.centroids[301:, 2]).all()


def test_rejoin_step_is_the_next_coverage_period_boundary():
    period = STATIC.cvt_steps
    assert [rejoin_step(STATIC, k) for k in (0, period - 1, period, 3 * period + 1)] == [
        period, period, 2 * period, 4 * period,
    ]


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"rejoined": {1: 10}}, r"rejoined\[1\]: robot 1 is not lost"),
        ({"lost": {1: 10}, "rejoined": {1: 10}}, r"rejoined\[1\] = 10 is outside"),
        ({"lost": {1: 10}, "lost_states": {1: 12}}, r"lost_states\[1\] = 12 is outside"),
        ({"lost_states": {1: 12}}, r"lost_states\[1\]: robot 1 is not lost"),
        (
            {"lost": {0: 5, 1: 5, 2: 5, 3: 5}, "rejoined": {0: 8}},
            "loses every robot at step 5",
        ),
    ],
)
def test_bad_rejoins_are_refused(options, message):
    with pytest.raises(ParameterError, match=message):
        run(STATIC, duration=0.1, **options)


def test_every_robot_may_be_lost_for_a_while_only_if_one_is_back_in_time():
    result = run(STATIC, duration=0.1, lost={0: 5, 1: 5, 2: 5, 3: 4}, rejoined={3: 5})
    assert not np.isnan(result.positions[5:, 3]).any()


@pytest.mark.parametrize("granted_before_the_loss", [True, False])
def test_a_restart_rejoins_at_its_granted_step_whichever_of_loss_and_grant_comes_first(
    granted_before_the_loss,
):
    period, loss = STATIC.cvt_steps, 262
    granted = rejoin_step(STATIC, loss)  # announced before the loss: held until it
    watch = RejoinWatch()
    watch.grant(granted - 2 * period)  # an earlier restart's rejoin, kept on /events
    for k in range(loss):  # the kept CoverageStates, its old self's cells in them
        watch.meet(k)
    assert watch.under_way
    assert watch.start() is None  # the kept grant is behind them
    if granted_before_the_loss:
        watch.grant(granted)
        assert watch.start() == granted
    watch.meet(loss)  # the CoverageState without its cell
    if not granted_before_the_loss:
        assert watch.start() is None
        watch.grant(granted)
    assert watch.start() == granted
    watch.meet(granted)  # the rejoin step passed without this robot: too late for it
    assert watch.start() is None


def test_a_fresh_robot_has_met_no_coverage():
    watch = RejoinWatch()
    assert (watch.under_way, watch.start()) == (False, None)


def test_a_restart_held_until_a_loss_just_before_a_boundary_is_back_at_the_boundary():
    # the tightest schedule of the graph: the robot died after its state of step 348 (a cell
    # there, no spray), the coordinator lost it at 349, the restart's announcement was held
    # until then and rejoins at the next step, a coverage boundary
    boundary = 7 * STATIC.cvt_steps
    states_lost = boundary - 1
    assert rejoin_step(STATIC, states_lost) == boundary
    result = run(
        STATIC,
        duration=1.6,
        lost={2: states_lost - 1},
        lost_states={2: states_lost},
        rejoined={2: boundary},
    )
    assert not np.isnan(result.centroids[states_lost - 1, 2]).any()
    assert np.isnan(result.spray_rates[states_lost - 1 : boundary, 2]).all()
    assert np.isnan(result.centroids[states_lost, 2]).all()
    assert np.array_equal(result.positions[boundary, 2], STATIC.robots.positions()[2])
    assert not np.isnan(result.spray_rates[boundary:, 2]).any()
