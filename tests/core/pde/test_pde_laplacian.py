"""The finite-volume 5-point Laplacian: conservation, symmetry, eigenpairs, accuracy."""

import numpy as np
import pytest
from fodiff_core.pde import Grid, flux_matrix, laplacian


def test_zero_flux_laplacian_conserves_the_weighted_sum_exactly():
    grid = Grid(nx=9, ny=6)
    w = grid.node_weights().ravel()
    residual = w @ laplacian(grid).toarray()
    assert np.abs(residual).max() < 1e-12


def test_weighted_laplacian_is_symmetric_and_negative_semidefinite():
    a = flux_matrix(Grid(nx=5, ny=7)).toarray()
    np.testing.assert_allclose(a, a.T, atol=0)
    eigenvalues = np.linalg.eigvalsh(a)
    assert eigenvalues.max() < 1e-12
    assert np.sum(np.abs(eigenvalues) < 1e-10) == 1  # only the constants are in the kernel


def test_cosine_modes_are_exact_eigenvectors_with_the_discrete_eigenvalue():
    grid = Grid(nx=12, ny=8)
    x, y = np.meshgrid(grid.x(), grid.y())
    mode = np.cos(np.pi * x) * np.cos(2 * np.pi * y)
    expected = (2 * np.cos(np.pi / 12) - 2) * 12**2 + (2 * np.cos(2 * np.pi / 8) - 2) * 8**2
    result = (laplacian(grid) @ mode.ravel()).reshape(grid.shape)
    np.testing.assert_allclose(result, expected * mode, atol=1e-10)


def test_interior_laplacian_is_exact_for_quadratics():
    grid = Grid(nx=6, ny=5)
    x, y = np.meshgrid(grid.x(), grid.y())
    field = 3 * x**2 - 2 * y**2 + x * y
    result = (laplacian(grid) @ field.ravel()).reshape(grid.shape)
    np.testing.assert_allclose(result[1:-1, 1:-1], 6 - 4, atol=1e-10)


def test_laplacian_of_a_zero_flux_function_converges_with_order_two():
    errors = []
    sizes = [8, 16, 32, 64]
    for n in sizes:
        grid = Grid(nx=n, ny=n)
        x, y = np.meshgrid(grid.x(), grid.y())
        field = np.cos(np.pi * x) * np.cos(np.pi * y) + x**2 * (1 - x) ** 2
        exact = -2 * np.pi**2 * np.cos(np.pi * x) * np.cos(np.pi * y) + 2 - 12 * x + 12 * x**2
        result = (laplacian(grid) @ field.ravel()).reshape(grid.shape)
        errors.append(np.abs(result - exact)[1:-1, 1:-1].max())
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert orders == pytest.approx([2.0] * 3, abs=0.25)
