"""The implicit step's linear solve ``(c0 W - k (A + R)) phi = b``, chosen by the walls.

With zero-flux walls (Neumann, ``p2 = 0``) on the vertex-centred grid the operator is
separable, ``W = W_y ⊗ W_x``, ``A = W_y ⊗ S_x + S_y ⊗ W_x``, and each axis pair
``(S, W)`` has the cosines ``cos(π m i / n)`` of the DCT-I as its generalised
eigenvectors, with eigenvalues ``-4 n^2 sin^2(π m / 2n)``. Then
``phi = V_y [(V_y^T B V_x) / D] V_x^T``: four small dense products instead of a sparse
triangular solve. A field clipped at zero needs a triangular solve instead:
``c0 W - k A`` is an M-matrix, so the sweeps of its Cholesky factors add only terms of one
sign and keep phi >= 0 exactly for inputs >= 0, where the cosine basis leaves round-off
negatives (1e-17) that the clip would count as wasted neutraliser. With zero-flux walls the
factor is banded (LAPACK ``pbtrs``); Robin and Dirichlet walls keep the sparse LU.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from types import MappingProxyType

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp
from scipy.linalg import cholesky_banded
from scipy.linalg.lapack import dpbtrs

from fodiff_core.errors import FodiffError
from fodiff_core.pde.boundary import Boundary
from fodiff_core.pde.grid import Grid

FloatArray = npt.NDArray[np.float64]
LinearSolve = Callable[[FloatArray], FloatArray]
"""``b -> phi`` on the free nodes (flat, row-major)."""


def _cosine_basis(n: int) -> tuple[FloatArray, FloatArray]:
    """``(V, mu)`` of one axis of ``n`` subdivisions: ``S V = W V diag(mu)``, ``V^T W V = I``."""
    index = np.arange(n + 1)
    basis = np.cos(np.pi * np.outer(index, index) / n)  # DCT-I, column m = mode m
    weights = np.full(n + 1, 1.0 / n)
    weights[[0, -1]] *= 0.5
    basis /= np.sqrt(weights @ basis**2)
    eigenvalues = -4.0 * n**2 * np.sin(np.pi * index / (2 * n)) ** 2
    return basis, eigenvalues


def cosine_solve(grid: Grid, c0: float, k: float) -> LinearSolve:
    """Solve ``(c0 W - k A) phi = b`` for zero-flux walls by the DCT-I eigenbasis."""
    vx, mux = _cosine_basis(grid.nx)
    vy, muy = _cosine_basis(grid.ny)
    inverse = 1.0 / (c0 - k * (muy[:, np.newaxis] + mux[np.newaxis, :]))
    vxt, vyt = vx.T.copy(), vy.T.copy()
    shape = grid.shape

    def solve(rhs: FloatArray) -> FloatArray:
        spectrum = (vyt @ rhs.reshape(shape) @ vx) * inverse
        result: FloatArray = (vy @ spectrum @ vxt).ravel()
        return result

    return solve


def banded_cholesky_solve(system: sp.spmatrix) -> LinearSolve:
    """Factorise the symmetric positive definite ``system`` as a band; solve by ``dpbtrs``."""
    matrix = sp.csr_matrix(system)
    rows, columns = matrix.nonzero()
    width = int(np.max(np.abs(rows - columns)))
    band = np.zeros((width + 1, matrix.shape[0]))
    for offset in range(width + 1):  # upper form: band[width - d, j] = system[j - d, j]
        band[width - offset, offset:] = matrix.diagonal(offset)
    factor = cholesky_banded(band)

    def solve(rhs: FloatArray) -> FloatArray:
        result, info = dpbtrs(factor, rhs)
        if info:
            raise FodiffError(f"LAPACK dpbtrs failed with info = {info}")
        solution: FloatArray = result
        return solution

    return solve


def sparse_lu_solve(system: sp.spmatrix) -> LinearSolve:
    """Factorise ``system`` once (any walls); the solve is two sparse triangular sweeps."""
    from scipy.sparse.linalg import splu  # noqa: PLC0415 (slow import; Robin and Dirichlet walls only)

    # the symmetric pattern suits the minimum-degree ordering of A^T + A
    solve: LinearSolve = splu(sp.csc_matrix(system), permc_spec="MMD_AT_PLUS_A").solve
    return solve


def _solver_kind(boundary: Boundary, clip_negative: bool) -> str:
    walls = (boundary.left, boundary.right, boundary.bottom, boundary.top)
    if not all(wall.kind == "neumann" and wall.p2 == 0.0 for wall in walls):
        return "sparse_lu"
    return "banded_cholesky" if clip_negative else "cosine"


# (grid, c0, k, system) -> solve, by the kind _solver_kind picks
_SOLVERS: Mapping[str, Callable[[Grid, float, float, sp.spmatrix], LinearSolve]] = MappingProxyType(
    {
        "banded_cholesky": lambda grid, c0, k, system: banded_cholesky_solve(system),
        "cosine": lambda grid, c0, k, system: cosine_solve(grid, c0, k),
        "sparse_lu": lambda grid, c0, k, system: sparse_lu_solve(system),
    }
)


def implicit_solve(
    grid: Grid,
    boundary: Boundary,
    *,
    clip_negative: bool,
    c0: float,
    k: float,
    system: sp.spmatrix,
) -> LinearSolve:
    """The solve of ``system = c0 W - k (A + R)`` on the free nodes, fastest for the walls.

    Args:
        grid: The grid.
        boundary: The walls; all zero-flux selects the cosine or the banded solve.
        clip_negative: Whether the field is clipped at 0 (a triangular solve keeps the
            sign exactly: banded Cholesky rather than the cosine basis).
        c0: The L1 weight of the newest sample.
        k: The diffusion coefficient.
        system: The same operator, assembled on the free nodes (used by the sparse LU).
    """
    return _SOLVERS[_solver_kind(boundary, clip_negative)](grid, c0, k, system)
