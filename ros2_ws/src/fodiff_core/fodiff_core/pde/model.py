"""The parameters of the tempered anomalous diffusion field, eq. (10)."""

from __future__ import annotations

from dataclasses import dataclass, field

from fodiff_core.errors import ParameterError, check_real
from fodiff_core.fractional import ExactHistory, HistoryMode, OustaloupHistory, SOEHistory
from fodiff_core.pde.boundary import Boundary
from fodiff_core.pde.grid import Grid
from fodiff_core.pde.spray import SprayShape


def _check_type(name: str, value: object, kinds: tuple[type, ...]) -> None:
    if not isinstance(value, kinds):
        allowed = ", ".join(kind.__name__ for kind in kinds)
        raise ParameterError(f"{name} = {value!r} is not one of {allowed}")


@dataclass(frozen=True)
class FieldModel:
    """Eq. (10): ``D^{alpha,lam} phi = k Laplace(phi) + sum_i g u_si + f_d``.

    Defaults are the paper's section 5.2 (alpha = 0.7, lambda = 1, k = 0.01, dt = 0.004,
    30x30 subdivisions, zero-flux walls).

    Attributes:
        alpha: Order of the tempered Caputo derivative, in (0, 1).
        lam: Tempering parameter lambda >= 0 (0 is the plain Caputo derivative).
        k: Diffusion coefficient, > 0.
        dt: Time step, > 0.
        grid: The vertex-centred grid.
        boundary: The wall conditions.
        history: How the L1 scheme keeps its history (exact, or sum-of-exponentials), or
            ``OustaloupHistory``: Oustaloup's filter instead of the L1 scheme.
        spray_shape: The shape function g of the sprays.
        clip_negative: Clip phi at 0 after each step and count the clipped amount as
            wasted neutraliser; ``False`` lets phi go negative (faithful to eq. 10).
    """

    alpha: float = 0.7
    lam: float = 1.0
    k: float = 0.01
    dt: float = 0.004
    grid: Grid = field(default_factory=Grid)
    boundary: Boundary = field(default_factory=Boundary)
    history: HistoryMode = field(default_factory=ExactHistory)
    spray_shape: SprayShape = field(default_factory=SprayShape)
    clip_negative: bool = True

    def __post_init__(self) -> None:
        check_real("alpha", self.alpha, low=0.0, high=1.0, low_open=True, high_open=True)
        check_real("lam", self.lam, low=0.0)
        check_real("k", self.k, low=0.0, low_open=True)
        check_real("dt", self.dt, low=0.0, low_open=True)
        _check_type("grid", self.grid, (Grid,))
        _check_type("boundary", self.boundary, (Boundary,))
        _check_type("history", self.history, (ExactHistory, SOEHistory, OustaloupHistory))
        _check_type("spray_shape", self.spray_shape, (SprayShape,))
        _check_type("clip_negative", self.clip_negative, (bool,))
