"""The initial field phi(x, y, 0): safe expressions of x and y, and .npy files of the grid."""

from pathlib import Path

import numpy as np
import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.pde import Grid
from fodiff_core.pde.initial import initial_field

GRID = Grid(20, 10)
KEY = "field.initial"


def _field(text: str, *, nonnegative: bool = True) -> np.ndarray:
    return initial_field(text, GRID, key=KEY, nonnegative=nonnegative)


def test_an_expression_is_evaluated_at_every_node_indexed_j_i():
    got = _field("1 + 2*x - y/4 + x*y**2")
    xx, yy = np.meshgrid(GRID.x(), GRID.y())
    assert got.shape == (11, 21)
    x, y = 7 / 20, 3 / 10
    assert got[3, 7] == pytest.approx(1 + 2 * x - y / 4 + x * y**2, rel=1e-15)
    np.testing.assert_allclose(got, 1 + 2 * xx - yy / 4 + xx * yy**2, rtol=1e-15)


def test_whitelisted_functions_and_constants_are_numpys():
    text = "exp(-((x-0.5)**2 + (y-0.5)**2)/0.01) + abs(sin(pi*x)) * sqrt(e) + -cos(0)"
    xx, yy = np.meshgrid(GRID.x(), GRID.y())
    expected = (
        np.exp(-((xx - 0.5) ** 2 + (yy - 0.5) ** 2) / 0.01)
        + np.abs(np.sin(np.pi * xx)) * np.sqrt(np.e)
        - 1.0
    )
    np.testing.assert_array_equal(_field(text, nonnegative=False), expected)


def test_a_constant_expression_fills_the_grid():
    np.testing.assert_array_equal(_field("2.5"), np.full(GRID.shape, 2.5))


@pytest.mark.parametrize(
    "text",
    [
        "__import__('os').system('true')",
        "x.real",
        "open('/etc/passwd')",
        "(lambda: 1)()",
        "[x][0]",
        "exp(x, out=x)",
        "exp(x, y)",
        "x if y else 1",
        "'text'",
        "True",
        "z + 1",
        "x % 2",
        "x @ y",
    ],
)
def test_anything_outside_the_whitelist_is_refused_naming_the_key(text):
    with pytest.raises(ParameterError, match=r"field\.initial: .* is not allowed.*allowed: numb"):
        _field(text)


def test_an_expression_that_does_not_parse_is_refused_naming_the_key():
    with pytest.raises(ParameterError, match=r"field\.initial = 'x \+' is neither a \.npy path"):
        _field("x +")


def test_huge_powers_overflow_to_inf_and_are_refused_at_once():
    with pytest.raises(ParameterError, match=r"field\.initial has the non-finite value inf"):
        _field("9**9**9")
    with pytest.raises(ParameterError, match=r"field\.initial has the non-finite value nan"):
        _field("log(x - 1)", nonnegative=False)


def test_negative_values_are_refused_when_the_model_clips_them():
    with pytest.raises(ParameterError, match=r"field\.initial has the negative value -0\.5 at"):
        _field("x - 0.5")
    assert _field("x - 0.5", nonnegative=False)[0, 0] == -0.5


def test_a_npy_file_of_the_grids_shape_is_read_as_is(tmp_path: Path):
    values = np.random.default_rng(4).random(GRID.shape)
    path = tmp_path / "phi0.npy"
    np.save(path, values)
    got = _field(str(path))
    np.testing.assert_array_equal(got, values)
    np.save(path, values.astype(np.float32))
    assert _field(str(path)).dtype == np.float64


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (np.zeros((21, 11)), r"has shape \(21, 11\); allowed shape \(11, 21\)"),
        (np.full((11, 21), np.nan), r"non-finite value nan at index \(0, 0\)"),
        (-np.ones((11, 21)), r"negative value -1\.0 at node \[j, i\] = \(0, 0\)"),
        (np.zeros((11, 21), dtype=complex), "holds complex values"),
        (np.array([["a"] * 21] * 11), "holds no numeric array"),
    ],
)
def test_a_bad_npy_file_is_refused_naming_the_key(tmp_path: Path, content, message):
    path = tmp_path / "bad.npy"
    np.save(path, content)
    with pytest.raises(ParameterError, match=rf"field\.initial.*{message}"):
        _field(str(path))


def test_a_missing_or_unreadable_npy_file_is_refused_naming_the_key(tmp_path: Path):
    with pytest.raises(ParameterError, match=r"field\.initial = '.*missing\.npy' cannot be read"):
        _field(str(tmp_path / "missing.npy"))
    garbage = tmp_path / "garbage.npy"
    garbage.write_bytes(b"not a numpy file")
    with pytest.raises(ParameterError, match=r"field\.initial = '.*garbage\.npy' cannot be read"):
        _field(str(garbage))
    pickled = tmp_path / "objects.npy"
    np.save(pickled, np.array([{"a": 1}], dtype=object), allow_pickle=True)
    with pytest.raises(ParameterError, match=r"cannot be read as a \.npy file"):
        _field(str(pickled))
