"""Time stepper of eq. (10): L1 scheme on ``e^{lam t} phi``, implicit in the Laplacian."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp

from fodiff_core.errors import ParameterError, check_finite_array
from fodiff_core.fractional import make_caputo
from fodiff_core.pde.boundary import assemble_boundary
from fodiff_core.pde.implicit import implicit_solve
from fodiff_core.pde.laplacian import flux_matrix
from fodiff_core.pde.metrics import FieldMetrics, field_metrics
from fodiff_core.pde.model import FieldModel
from fodiff_core.pde.sources import PointSource, bilinear_weights
from fodiff_core.pde.spray import Spray, spray_inflow

FloatArray = npt.NDArray[np.float64]


def _node_array(name: str, value: npt.ArrayLike, shape: tuple[int, int]) -> FloatArray:
    """``value`` as a finite float64 node array of ``shape``, or raise ParameterError."""
    array = np.array(value, dtype=np.float64)
    if array.shape != shape:
        raise ParameterError(f"{name} has shape {array.shape}; allowed shape {shape}")
    check_finite_array(name, array, "finite reals")
    return array


def _check_spray(number: int, position: tuple[float, float], rate: float) -> None:
    """Raise ParameterError where ``Spray(position, rate)`` would (two floats and a rate)."""
    try:
        x, y = position
        valid = 0.0 <= x <= 1.0 and 0.0 <= y <= 1.0 and rate <= 0.0
    except (TypeError, ValueError):
        valid = False
    if not valid:
        try:
            Spray(position, rate)  # its message names the bad value and the allowed range
        except ParameterError as err:
            raise ParameterError(f"sprays[{number}]: {err}") from err
        raise ParameterError(f"sprays[{number}] = {position!r}, {rate!r} is not a spray")


class FieldSolver:
    """Advances the concentration phi of eq. (10) one step of ``dt`` at a time.

    Scheme (step k -> k+1, for the nodes not fixed by a Dirichlet wall)::

        c0 phi^{k+1} - memory = k L_h phi^{k+1} + f^{k+1}

    with ``c0``/``memory`` the L1 scheme of the tempered Caputo derivative (eq. 10,
    ``fractional.CaputoL1``), ``L_h`` the finite-volume 5-point Laplacian with the walls'
    Robin terms, and ``f^{k+1}`` the inputs of the step. The equation is multiplied by the
    node weights, so the constant matrix ``c0 W - k (A + R)`` is symmetric; its solve
    is set up once (``pde.implicit``: the DCT-I basis for zero-flux walls
    without clipping, else sparse LU).

    Inputs of a step: the point sources at ``t_{k+1}`` (position and strength, implicit);
    the sprays as given to ``advance``, i.e. at the robots' positions at ``t_k`` and with
    their rate held over the step (the lockstep protocol of docs/architecture.md). A Dirichlet node
    stays at its wall value, so what is injected there is lost. With ``clip_negative`` the
    solved nodes are clipped at 0 before the step is committed to the L1 history, and the
    clipped amount ``-sum(w * min(phi, 0))`` accumulates as ``wasted``.

    Attributes:
        model: The field's parameters.
        step: The current step k; the field is phi at ``t_k = k dt``.
    """

    def __init__(
        self,
        model: FieldModel,
        sources: Sequence[PointSource] = (),
        initial: npt.ArrayLike | None = None,
    ) -> None:
        """Set up the field at t = 0.

        Args:
            model: The field's parameters.
            sources: Point sources ``f_d`` (eqs. 29-30).
            initial: phi at t = 0, shape ``grid.shape``; zeros if omitted. Nodes on a
                Dirichlet wall take the wall's value.

        Raises:
            ParameterError: A bad model, source or initial field.
        """
        if not isinstance(model, FieldModel):
            raise ParameterError(f"model = {model!r} is not one of FieldModel")
        for number, source in enumerate(sources):
            if not isinstance(source, PointSource):
                raise ParameterError(f"sources[{number}] = {source!r} is not one of PointSource")
        self.model = model
        self.step = 0
        grid = model.grid
        self._shape = grid.shape
        self._weights = grid.node_weights().ravel()
        self._sources = tuple(sources)
        self._stamps: dict[int, tuple[tuple[float, float], npt.NDArray[np.intp], FloatArray]] = {}
        self._wasted = 0.0

        terms = assemble_boundary(grid, model.boundary)
        fixed = np.flatnonzero(terms.fixed)
        # every node free (no Dirichlet wall): views instead of gathers and scatters
        self._free: npt.NDArray[np.intp] | slice = (
            np.flatnonzero(~terms.fixed) if fixed.size else slice(None)
        )
        start = np.zeros(self._shape) if initial is None else initial
        phi = _node_array("initial", start, self._shape).ravel()
        phi[fixed] = terms.fixed_values[fixed]
        self._phi = phi
        self._free_weights = self._weights[self._free]

        self._derivative = make_caputo(  # L1, or Oustaloup's filter (field.history)
            model.alpha, model.dt, model.lam, shape=self._free_weights.shape, history=model.history
        )
        self._derivative.commit(phi[self._free].copy())  # f_0, checked above
        # eq. (10) times W: k (A + R) is the diffusion with the walls' Robin terms.
        operator = sp.csr_matrix(model.k * (flux_matrix(grid) + sp.diags(terms.robin_diag)))
        rows = operator[self._free]
        c0 = self._derivative.c0
        system = sp.diags(c0 * self._free_weights) - rows[:, self._free]
        self._solve = implicit_solve(
            grid, model.boundary, clip_negative=model.clip_negative, c0=c0, k=model.k, system=system
        )
        constant = model.k * terms.robin_const[self._free] + rows[:, fixed] @ phi[fixed]
        self._constant: FloatArray | None = constant if constant.any() else None
        # settle(): the last solved phi, not yet in the L1 history, and the next step's
        # spray-free inputs (history term, point sources).
        self._uncommitted: FloatArray | None = None
        self._prepared: tuple[FloatArray, FloatArray] | None = None

    @property
    def t(self) -> float:
        """Current time ``t_k = k dt``."""
        return self.step * self.model.dt

    @property
    def phi(self) -> FloatArray:
        """Concentration at ``t_k``, shape ``grid.shape``, read-only view."""
        view = self._phi.reshape(self._shape)
        view.flags.writeable = False
        return view

    def sensors(self) -> FloatArray:
        """Concentration at the interior nodes (the sensors), shape ``(ny - 1, nx - 1)``."""
        return self.model.grid.sensors(self._phi.reshape(self._shape)).copy()

    def metrics(self) -> FieldMetrics:
        """Amount, norms, peak and cumulative wasted neutraliser at ``t_k``."""
        return field_metrics(self._phi, self._weights, self._wasted)

    def advance(self, sprays: Sequence[Spray] = (), forcing: npt.ArrayLike | None = None) -> None:
        """Advance phi from ``t_k`` to ``t_{k+1}``.

        Args:
            sprays: The actuators' sprays for this step (positions at ``t_k``, rates held).
            forcing: Optional extra source density ``f(x, y, t_{k+1})`` on the nodes,
                shape ``grid.shape`` (e.g. a manufactured solution's forcing).

        Raises:
            ParameterError: A spray that is not a Spray, a bad forcing array, or a moving
                source that has left the unit square.
        """
        for number, spray in enumerate(sprays):
            if not isinstance(spray, Spray):
                raise ParameterError(f"sprays[{number}] = {spray!r} is not one of Spray")
        self.advance_sprays(
            [spray.position for spray in sprays], [spray.rate for spray in sprays], forcing
        )

    def advance_sprays(
        self,
        positions: Sequence[tuple[float, float]],
        rates: Sequence[float],
        forcing: npt.ArrayLike | None = None,
    ) -> None:
        """``advance`` with the sprays as positions and rates, without making Spray objects.

        The sprays are checked as Spray checks them (position in the unit square, rate
        <= 0), by plain comparisons.

        Raises:
            ParameterError: A position or rate Spray refuses, ``positions`` and ``rates``
                of different lengths, a bad forcing array, or a moving source that has
                left the unit square.
        """
        if len(positions) != len(rates):
            raise ParameterError(
                f"{len(positions)} spray positions and {len(rates)} rates; allowed: as many"
            )
        spraying = [number for number, rate in enumerate(rates) if rate != 0.0]
        for number in spraying:  # adding 0 changes nothing: rate 0 is not spread
            _check_spray(number, positions[number], rates[number])
        memory, prepared_inflow = self._next_inputs()
        rhs = memory + prepared_inflow[self._free]  # a new array: the prepared inputs stay
        if spraying:
            # eq. (10): sum_i g(x, y; l_i) u_si, g normalised to a unit discrete integral
            rhs += spray_inflow(
                self.model.grid,
                self.model.spray_shape,
                [positions[number] for number in spraying],
                [rates[number] for number in spraying],
            )[self._free]
        if forcing is not None:
            rhs += (self._weights * _node_array("forcing", forcing, self._shape).ravel())[
                self._free
            ]
        if self._constant is not None:
            rhs += self._constant
        phi = self._solve(rhs)
        if self.model.clip_negative:
            self._wasted -= float(np.dot(self._free_weights, np.minimum(phi, 0.0)))
            np.maximum(phi, 0.0, out=phi)
        self._phi[self._free] = phi
        self._uncommitted = phi
        self._prepared = None
        self.step += 1

    def settle(self) -> None:
        """Do now the part of the next ``advance`` that needs no spray.

        That is: commit the last solved phi to the L1 history, and compute the next step's
        history term and point sources. ``advance`` does whatever is left, so calling this
        is optional and changes no number. The field node calls it right after publishing
        the field, while the coordinator works: that takes it off the lockstep's critical
        path (the last spray command in, the next field state out).

        Raises:
            ParameterError: A moving source that has left the unit square by ``t_{k+1}``.
        """
        self._next_inputs()

    def _next_inputs(self) -> tuple[FloatArray, FloatArray]:
        """The next step's weighted history term (free nodes) and point-source inflow."""
        if self._prepared is None:
            if self._uncommitted is not None:
                self._derivative.commit(self._uncommitted)
                self._uncommitted = None
            t_next = (self.step + 1) * self.model.dt
            self._prepared = (
                self._free_weights * self._derivative.memory(),
                self._source_inflow(t_next),
            )
        return self._prepared

    def _source_inflow(self, t: float) -> FloatArray:
        """Amount per unit time the point sources inject into each node at ``t`` (eq. 30)."""
        inflow = np.zeros(self._weights.size)
        for number, source in enumerate(self._sources):
            position = source.path.position(t)
            cached = self._stamps.get(number)
            if cached is None or cached[0] != position:
                try:
                    indices, shares = bilinear_weights(self.model.grid, *position)
                except ParameterError as err:
                    raise ParameterError(
                        f"sources[{number}] at t = {t!r} is at {position!r}, outside the "
                        f"unit square [0, 1] x [0, 1]"
                    ) from err
                cached = (position, indices, shares)
                self._stamps[number] = cached
            inflow[cached[1]] += source.strength.value(t) * cached[2]
        return inflow
