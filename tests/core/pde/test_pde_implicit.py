"""The cosine (DCT-I) and banded Cholesky solves of zero-flux walls agree with the sparse LU."""

import numpy as np
import pytest
import scipy.sparse as sp
from fodiff_core.pde import Boundary, Grid, Wall, flux_matrix
from fodiff_core.pde.implicit import (
    banded_cholesky_solve,
    cosine_solve,
    implicit_solve,
    sparse_lu_solve,
)


def _system(grid: Grid, c0: float, k: float) -> sp.csr_matrix:
    return sp.csr_matrix(sp.diags(c0 * grid.node_weights().ravel()) - k * flux_matrix(grid))


@pytest.mark.parametrize(("nx", "ny"), [(30, 30), (20, 7), (2, 3)])
def test_cosine_cholesky_and_lu_solves_agree_to_1e_12(nx: int, ny: int) -> None:
    grid = Grid(nx=nx, ny=ny)
    c0, k = 47.7, 0.01 * 40.0  # a stiff k as well as the paper's c0 at dt = 0.004
    system = _system(grid, c0, k)
    rhs = np.random.default_rng(3).normal(size=grid.shape).ravel()
    lu = sparse_lu_solve(system)(rhs)
    for solve in (cosine_solve(grid, c0, k), banded_cholesky_solve(system)):
        phi = solve(rhs)
        assert np.max(np.abs(phi - lu)) <= 1e-12 * np.max(np.abs(lu))
        np.testing.assert_allclose(system @ phi, rhs, rtol=0.0, atol=1e-12 * np.max(np.abs(rhs)))


def test_cosine_solve_conserves_the_amount_of_the_right_hand_side() -> None:
    # 1^T A = 0: the amount of phi is exactly sum(b) / c0 (the mass balance of eq. 10)
    grid = Grid(nx=30, ny=30)
    rhs = np.random.default_rng(4).uniform(size=grid.shape).ravel()
    phi = cosine_solve(grid, 47.7, 0.01)(rhs)
    amount = grid.node_weights().ravel() @ phi
    assert amount == pytest.approx(rhs.sum() / 47.7, rel=1e-13)


def test_triangular_solves_keep_the_field_nonnegative_exactly_where_the_cosine_does_not():
    # why a clipped field takes a triangular solve: a point source, the uncontrolled case
    grid = Grid(nx=30, ny=30)
    system = _system(grid, 47.7, 0.01)
    rhs = np.zeros(grid.shape)
    rhs[6, 24] = 20.0
    assert np.min(sparse_lu_solve(system)(rhs.ravel())) >= 0.0
    assert np.min(banded_cholesky_solve(system)(rhs.ravel())) >= 0.0
    assert np.min(cosine_solve(grid, 47.7, 0.01)(rhs.ravel())) < 0.0


@pytest.mark.parametrize(
    ("wall", "clip", "solver"),
    [
        (Wall(), False, "cosine"),
        (Wall(p1=0.5), False, "cosine"),  # a constant flux leaves the matrix unchanged
        (Wall(), True, "cholesky"),
        (Wall(p2=-1.0), False, "lu"),
        (Wall(kind="dirichlet", value=1.0), False, "lu"),
    ],
)
def test_walls_and_clipping_choose_the_solve(wall: Wall, clip: bool, solver: str) -> None:
    grid = Grid(nx=6, ny=5)
    system = _system(grid, 10.0, 0.1)
    rhs = np.arange(float(system.shape[0]))
    chosen = implicit_solve(
        grid, Boundary(top=wall), clip_negative=clip, c0=10.0, k=0.1, system=system
    )
    expected = {
        "cholesky": banded_cholesky_solve(system),
        "cosine": cosine_solve(grid, 10.0, 0.1),
        "lu": sparse_lu_solve(system),
    }[solver]
    assert np.array_equal(chosen(rhs), expected(rhs))
