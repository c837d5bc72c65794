"""Sum-of-exponentials (SOE) approximations of completely monotone kernels.

A kernel with a Laplace representation ``k(t) = ∫_0^∞ e^{-ts} s^{a-1} φ(s) ds`` (``φ``
smooth and positive) is approximated on ``[t_min, t_max]`` by ``Σ_l w_l e^{-s_l t}``:

1. substitute ``s = e^x`` and apply the trapezoid rule on the whole lattice ``x_j = j h``
   (spectrally accurate: the integrand is analytic in a strip and decays at both ends);
2. drop the nodes ``s_j > s_max`` (upper incomplete-gamma bound) and sum the nodes with
   ``t_max s_j`` below the tolerance in closed form (a geometric series) into one node at 0;
3. compress the nodes with ``s_j < 1/t_max`` (on which ``e^{-ts}`` is nearly a polynomial)
   into a few Gauss nodes of their discrete measure (Lanczos);
4. measure the relative error on a dense logarithmic grid, refining ``h`` and the number of
   Gauss nodes until it is below the tolerance.

Used kernels: ``t^{-a}`` (``φ = 1/Γ(a)``), the L1 and product-trapezoid kernels, and the
Grünwald-Letnikov weights ``ω_m = Γ(m+β) / (Γ(β) m!)``, whose representation in the lag
``m`` has ``a = 1 - β``, ``φ(v) = sin(πβ)/π (v/(e^v - 1))^β``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import eigh_tridiagonal
from scipy.special import gammainccinv, gammaln, poch

from fodiff_core.errors import FodiffError, check_real

FloatArray = NDArray[np.float64]
_GRID_POINTS = 2000
_MAX_REFINEMENTS = 40
_COARSE_STRIDE = 16
_EPS = float(np.finfo(np.float64).eps)


@dataclass(frozen=True, eq=False)
class ExponentialSum:
    """The function ``t -> Σ_l weights[l] exp(-rates[l] t)``.

    Attributes:
        rates: the decay rates ``s_l >= 0`` (read-only array).
        weights: the weights ``w_l`` (read-only array, same length).
    """

    rates: FloatArray
    weights: FloatArray

    def __call__(self, t: ArrayLike) -> FloatArray:
        """Evaluate the sum at the times ``t`` (any shape)."""
        times = np.asarray(t, dtype=np.float64)
        # (-t) r is -(t r) exactly; one matrix, exponentiated in place (a few hundred KB
        # each on the SOE fit's grid: every fresh one costs its page faults)
        exponents = np.multiply.outer(-times, self.rates)
        result: FloatArray = np.exp(exponents, out=exponents) @ self.weights
        return result

    def __len__(self) -> int:
        """Number of exponentials."""
        return int(self.rates.size)


def _frozen(rates: FloatArray, weights: FloatArray) -> ExponentialSum:
    order = np.argsort(rates)
    rates, weights = rates[order], weights[order]
    rates.setflags(write=False)
    weights.setflags(write=False)
    return ExponentialSum(rates, weights)


def _check_window(t_min: float, t_max: float, tolerance: float) -> tuple[float, float, float]:
    low = check_real("t_min", t_min, low=0.0, low_open=True)
    high = check_real("t_max", t_max, low=low, low_open=True)
    tol = check_real("tolerance", tolerance, low=1e-12, high=0.1)
    return low, high, tol


def _gauss_rule(
    rates: FloatArray, weights: FloatArray, count: int
) -> tuple[FloatArray, FloatArray]:
    """Gauss quadrature with ``count`` nodes of the discrete measure ``Σ w_j δ(s - s_j)``.

    Lanczos with full reorthogonalisation on ``diag(s)``; the rule integrates polynomials of
    degree ``2 count - 1`` against the measure exactly, and keeps positive weights.
    """
    if count >= rates.size:
        return rates, weights
    scale = float(rates.max()) or 1.0
    diagonal = rates / scale
    basis = np.zeros((count, rates.size))
    alphas = np.zeros(count)
    betas = np.zeros(count)
    vector = np.sqrt(weights)
    norm0 = float(np.linalg.norm(vector))
    vector = vector / norm0
    used = count
    for k in range(count):
        basis[k] = vector
        w = diagonal * vector
        alphas[k] = vector @ w
        w -= basis[: k + 1].T @ (basis[: k + 1] @ w)
        w -= basis[: k + 1].T @ (basis[: k + 1] @ w)
        betas[k] = float(np.linalg.norm(w))
        if betas[k] <= 1e-14:
            used = k + 1
            break
        vector = w / betas[k]
    nodes, vectors = eigh_tridiagonal(alphas[:used], betas[: used - 1])
    return np.clip(nodes, 0.0, None) * scale, norm0**2 * vectors[0] ** 2


def _relative_error(soe: ExponentialSum, times: FloatArray, exact: FloatArray) -> float:
    return float(np.max(np.abs(soe(times) - exact) / exact))


def _laplace_soe(
    a: float,
    log_phi: Callable[[FloatArray], FloatArray],
    kernel: Callable[[FloatArray], FloatArray],
    window: tuple[float, float, float],
) -> ExponentialSum:
    """SOE of ``k(t) = ∫ e^{-ts} s^{a-1} φ(s) ds`` on ``[t_min, t_max]``, 0 < a < 1.

    ``φ`` must be positive and non-increasing; ``kernel`` is the exact ``k`` used to verify.
    """
    t_min, t_max, tol = window
    grid = np.geomspace(t_min, t_max, _GRID_POINTS)
    exact = kernel(grid)
    coarse_grid, coarse_exact = grid[::_COARSE_STRIDE].copy(), exact[::_COARSE_STRIDE].copy()

    def within(soe: ExponentialSum, bound: float) -> bool:
        """Whether the relative error on the grid is <= ``bound``.

        Most candidates fail, and every 16th grid point shows it at a 16th of the cost. A
        coarse error counts as a failure only above ``bound`` by more than the round-off of
        the sum (positive terms: its points may differ from the whole grid's in the last
        bits, as numpy blocks the product); otherwise the whole grid decides, so the SOE
        chosen is the same bit for bit.
        """
        slack = 16.0 * len(soe) * _EPS
        if _relative_error(soe, coarse_grid, coarse_exact) > bound + slack:
            return False
        return _relative_error(soe, grid, exact) <= bound

    log_s_max = float(np.log(gammainccinv(a, tol / 8.0) / t_min))  # upper tail <= tol/8
    log_s_far = float(np.log(tol / 8.0 / t_max))  # e^{-t s} = 1 - O(tol/8)

    def lattice(h: float) -> tuple[FloatArray, FloatArray]:
        first, last = int(np.ceil(log_s_far / h)), int(np.ceil(log_s_max / h))
        x = h * np.arange(first, last + 1, dtype=np.float64)
        rates = np.exp(x)
        weights = h * np.exp(a * x + log_phi(rates))
        # the lattice below x_first, summed as a geometric series into one node at s = 0
        below = h * (first - 1)
        lump = h * np.exp(a * below + log_phi(np.array([np.exp(below)])))
        lump /= -np.expm1(-a * h)
        return np.concatenate(([0.0], rates)), np.concatenate((lump, weights))

    h = 1.0
    for _ in range(_MAX_REFINEMENTS):
        rates, weights = lattice(h)
        if within(_frozen(rates, weights), tol / 4.0):
            break
        h *= 0.9
    else:
        raise FodiffError(f"SOE lattice did not reach tolerance {tol} (a = {a})")
    small = rates < 1.0 / t_max
    for count in range(2, _MAX_REFINEMENTS):
        nodes, masses = _gauss_rule(rates[small], weights[small], count)
        soe = _frozen(
            np.concatenate((nodes, rates[~small])), np.concatenate((masses, weights[~small]))
        )
        if within(soe, 0.9 * tol):
            return soe
    raise FodiffError(f"SOE compression did not reach tolerance {tol} (a = {a})")


def power_law_soe(exponent: float, t_min: float, t_max: float, tolerance: float) -> ExponentialSum:
    """SOE of ``t^{-exponent}`` on ``[t_min, t_max]`` with relative error <= ``tolerance``.

    Uses ``t^{-a} = 1/Γ(a) ∫_0^∞ s^{a-1} e^{-ts} ds``; ``exponent = 0`` is the constant 1,
    represented exactly by one exponential of rate 0.

    Args:
        exponent: ``a`` in ``[0, 1)``.
        t_min: left end of the window, > 0.
        t_max: right end of the window, > t_min.
        tolerance: relative error allowed, in ``[1e-12, 0.1]``.
    """
    a = check_real("exponent", exponent, low=0.0, high=1.0, high_open=True)
    return _power_law_soe(a, *_check_window(t_min, t_max, tolerance))


@lru_cache(maxsize=64)
def _power_law_soe(a: float, t_min: float, t_max: float, tolerance: float) -> ExponentialSum:
    if a == 0.0:
        return _frozen(np.zeros(1), np.ones(1))
    log_gamma = float(gammaln(a))
    return _laplace_soe(
        a,
        lambda s: np.full_like(s, -log_gamma),
        lambda t: t ** (-a),
        (t_min, t_max, tolerance),
    )


def grunwald_weights(order: float, count: int) -> FloatArray:
    """The Grünwald-Letnikov weights ``ω_m = Γ(m+β)/(Γ(β) m!)`` of ``(1-z)^{-β}``, m < count."""
    ratios = (np.arange(count - 1, dtype=np.float64) + order) / np.arange(1, count)
    return np.concatenate(([1.0], np.cumprod(ratios)))


def grunwald_soe(order: float, m_min: float, m_max: float, tolerance: float) -> ExponentialSum:
    """SOE of the Grünwald-Letnikov weights ``ω_m`` as a function of the lag ``m``.

    ``ω_m = sin(πβ)/π ∫_0^∞ e^{-mv} (e^v - 1)^{-β} dv`` (a Beta integral), so
    ``ω_m ≈ Σ w_l e^{-v_l m}`` for ``m`` in ``[m_min, m_max]`` with relative error
    <= ``tolerance``. ``β = 1`` (all ``ω_m = 1``) is one exponential of rate 0.

    Args:
        order: ``β`` in ``(0, 1]``.
        m_min: smallest lag, > 0.
        m_max: largest lag, > m_min.
        tolerance: relative error allowed, in ``[1e-12, 0.1]``.
    """
    beta = check_real("order", order, low=0.0, high=1.0, low_open=True)
    return _grunwald_soe(beta, *_check_window(m_min, m_max, tolerance))


@lru_cache(maxsize=64)
def _grunwald_soe(beta: float, m_min: float, m_max: float, tolerance: float) -> ExponentialSum:
    if beta == 1.0:
        return _frozen(np.zeros(1), np.ones(1))
    log_c = float(np.log(np.sin(np.pi * beta) / np.pi))

    def log_phi(v: FloatArray) -> FloatArray:
        # log(v / (e^v - 1)) without overflow
        result: FloatArray = log_c + beta * (np.log(v) - v - np.log(-np.expm1(-v)))
        return result

    def kernel(m: FloatArray) -> FloatArray:
        result: FloatArray = _gamma_ratio(m, beta) * np.exp(-gammaln(beta))
        return result

    return _laplace_soe(1.0 - beta, log_phi, kernel, (m_min, m_max, tolerance))


_STIRLING = np.array([1.0 / 12.0, -1.0 / 360.0, 1.0 / 1260.0, -1.0 / 1680.0])
_STIRLING_FROM = 30.0


def _gamma_ratio(m: FloatArray, beta: float) -> FloatArray:
    """``Γ(m+β)/Γ(m+1)`` to full precision: the difference of two Stirling series for m >= 30.

    ``scipy.special.poch`` loses digits for large m (about 1e-11 at m = 1e5).
    """
    large = np.maximum(m, _STIRLING_FROM)
    z1, z2 = large + beta, large + 1.0
    powers = 2 * np.arange(len(_STIRLING)) + 1
    series = (np.power.outer(1.0 / z1, powers) - np.power.outer(1.0 / z2, powers)) @ _STIRLING
    log_ratio = (
        (beta - 1.0) * (np.log(z2) - 1.0) + (z1 - 0.5) * np.log1p((beta - 1.0) / z2) + series
    )
    result: FloatArray = np.where(m >= _STIRLING_FROM, np.exp(log_ratio), poch(m + 1.0, beta - 1.0))
    return result
