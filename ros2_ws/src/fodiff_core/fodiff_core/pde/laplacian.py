"""The 5-point Laplacian in finite-volume form on the vertex-centred grid (eq. 10)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from fodiff_core.pde.grid import Grid


def _axis_stiffness(n: int) -> sp.csr_matrix:
    """1-D flux differences ``(u_{i+1} - u_i)/h + (u_{i-1} - u_i)/h`` with zero flux at the ends."""
    h = 1.0 / n
    off = np.full(n, 1.0 / h)
    diagonal = np.full(n + 1, -2.0 / h)
    diagonal[[0, -1]] = -1.0 / h
    return sp.diags([off, diagonal, off], [-1, 0, 1], format="csr")


def flux_matrix(grid: Grid) -> sp.csr_matrix:
    """The weighted Laplacian ``A = W L_h`` with zero-flux walls, on flat row-major nodes.

    Row ``p`` of ``A @ phi`` is the net diffusive flux (per unit ``k``) into the control
    volume of node ``p``: the 5-point differences times the face lengths (half faces on
    the walls). ``A`` is symmetric and its columns sum to zero, so ``w^T L_h = 1^T A = 0``:
    the Laplacian conserves the amount ``sum(w * phi)`` exactly.
    """
    wx = sp.diags(grid.weights_x())
    wy = sp.diags(grid.weights_y())
    return sp.csr_matrix(
        sp.kron(wy, _axis_stiffness(grid.nx)) + sp.kron(_axis_stiffness(grid.ny), wx)
    )


def laplacian(grid: Grid) -> sp.csr_matrix:
    """The discrete Laplacian ``L_h = W^{-1} A`` with zero-flux walls (density per density)."""
    inverse_weights = sp.diags(1.0 / grid.node_weights().ravel())
    return sp.csr_matrix(inverse_weights @ flux_matrix(grid))
