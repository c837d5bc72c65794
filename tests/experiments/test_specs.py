"""Sweep specs: lists, inclusive ranges, grids, and every class of bad spec refused."""

from __future__ import annotations

import pytest
from fodiff_experiments.errors import SpecError
from fodiff_experiments.specs import Axis, grid, parse_axis


def test_list_gives_the_values_in_order_with_the_parameter_types() -> None:
    assert parse_axis("spray.gamma=0.4,0.6,0.9") == Axis("spray.gamma", (0.4, 0.6, 0.9))
    assert parse_axis("robots.count=1,2").values == (1, 2)
    assert parse_axis("control.enabled=true,False").values == (True, False)
    assert parse_axis("field.spray_shape=disc,delta").values == ("disc", "delta")


def test_range_includes_both_ends_without_round_off() -> None:
    assert parse_axis("spray.gamma=0.4:0.9:0.1").values == (0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
    assert parse_axis("spray.hir=35:0:-5").values == (35.0, 30.0, 25.0, 20.0, 15.0, 10.0, 5.0, 0.0)
    assert parse_axis("field.nx=10:20:5").values == (10, 15, 20)
    assert parse_axis("spray.gamma=0.5:0.5:0.1").values == (0.5,)


def test_grid_is_the_product_with_the_first_axis_slowest() -> None:
    axes = [Axis("spray.gamma", (0.5, 0.7)), Axis("spray.hir", (0.0, 5.0, 10.0))]
    points = grid(axes)
    assert len(points) == 6
    assert points[0] == {"spray.gamma": 0.5, "spray.hir": 0.0}
    assert points[3] == {"spray.gamma": 0.7, "spray.hir": 0.0}


def test_unknown_key_names_the_nearest_known_keys() -> None:
    with pytest.raises(SpecError, match=r"unknown parameter 'spray\.gama'; nearest known: "
                       r"spray\.gamma"):
        parse_axis("spray.gama=0.5")


def test_empty_spec_is_refused() -> None:
    with pytest.raises(SpecError, match="empty spec"):
        parse_axis("spray.gamma=")
    with pytest.raises(SpecError, match="empty item"):
        parse_axis("spray.gamma=0.5,,0.7")
    with pytest.raises(SpecError, match="empty range part"):
        parse_axis("spray.gamma=0.4::0.1")


def test_step_of_the_wrong_sign_or_zero_is_refused() -> None:
    with pytest.raises(SpecError, match=r"runs down from 0\.9 to 0\.4 but the step 0\.1 goes "
                       r"the other way \(empty range\)"):
        parse_axis("spray.gamma=0.9:0.4:0.1")
    with pytest.raises(SpecError, match="runs up"):
        parse_axis("spray.gamma=0.4:0.9:-0.1")
    with pytest.raises(SpecError, match=r"step of '0\.4:0\.9:0' is 0"):
        parse_axis("spray.gamma=0.4:0.9:0")


def test_wrong_type_gets_the_scenario_message() -> None:
    with pytest.raises(SpecError, match=r"spray\.gamma = 'high' has type str; expected float"):
        parse_axis("spray.gamma=0.5,high")
    with pytest.raises(SpecError, match=r"robots\.count = '2\.5' is not an integer"):
        parse_axis("robots.count=2.5")
    with pytest.raises(SpecError, match=r"control\.enabled = 'yes' has type str; expected bool"):
        parse_axis("control.enabled=yes")
    with pytest.raises(SpecError, match="only numbers take ranges"):
        parse_axis("field.spray_shape=a:b:c")


def test_value_out_of_range_gets_the_scenario_message() -> None:
    with pytest.raises(
        SpecError, match=r"spray\.gamma = 1\.2 is outside the allowed range \(0\.0, 1\.0\]"
    ):
        parse_axis("spray.gamma=0.4:1.2:0.4")
    with pytest.raises(SpecError, match=r"field\.spray_shape = 'square' is not one of"):
        parse_axis("field.spray_shape=square")


def test_key_given_twice_and_list_parameters_are_refused() -> None:
    with pytest.raises(SpecError, match="more than once"):
        grid([Axis("spray.gamma", (0.5,)), Axis("spray.gamma", (0.7,))])
    with pytest.raises(SpecError, match="lists cannot be swept"):
        parse_axis("robots.initial_positions=0.1")
    with pytest.raises(SpecError, match="expected KEY=SPEC"):
        parse_axis("spray.gamma")
