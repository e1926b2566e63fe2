"""Steps next to the fixed point from its monodromy, instead of integrating them (Fig. 6 study).

Once a walk from a perturbed start is back within ``tol`` of the period-1 fixed point z* (in
the section's scaled max-norm), its next step is z* + DG (z − z*) with DG the exact monodromy
the limit cycle already carries (`FloquetMultipliers.matrix`); Taylor's remainder is
½ ‖D²G‖ ‖z − z*‖², ~1e-12 of the scale at ``tol`` = 1e-6, far below what separates the
computed map from z* anyway: the integrated steps settle on the computed map's own fixed point,
within Newton's tolerance (100 rtol of the scale) of z*, while the linear ones go to z* itself
(measured on the stable Table I biped on the 0.30 m back rocker, |λ| 0.46: 9.6e-9 of the scale
apart at most over 100 steps, the portrait within 3e-7 rad, rad/s and s). A prediction that
would leave the ``tol`` ball (an unstable or slowly decaying direction) is not used: that step
is integrated.

Within such a step the motion is the fixed point's own step to the same order, so its phase
portrait (and its period) is the fixed point's recorded step, taken once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from dynamics.analysis.newton import FloatArray
from dynamics.analysis.section import Section
from dynamics.simulation.results import History

LINEAR_TOL = 1e-6
"""Scaled distance max |z − z*| / scale below which a step is taken from DG (module docs)."""


@dataclass(frozen=True)
class LinearTail:
    """The gait map next to its fixed point, linearised (module docstring).

    Attributes
    ----------
    section : Section
        The gait map on its free coordinates.
    fixed_state : ndarray, shape (12,)
        The period-1 fixed point (`LimitCycle.state`).
    jacobian : ndarray, shape (n, n)
        DG at the fixed point on the free coordinates (`FloquetMultipliers.matrix`).
    tol : float
        The scaled radius within which (both ends of) a step is linearised.
    """

    section: Section
    fixed_state: FloatArray
    jacobian: FloatArray
    tol: float = LINEAR_TOL

    def __post_init__(self) -> None:
        n = len(self.section.free)
        if np.shape(self.fixed_state) != (12,) or np.shape(self.jacobian) != (n, n):
            raise ValueError(f"LinearTail needs a (12,) fixed state and an ({n}, {n}) DG")
        if not (np.all(np.isfinite(self.jacobian)) and 0.0 < self.tol < 1e-3):
            raise ValueError("LinearTail needs a finite DG and 0 < tol < 1e-3")

    @cached_property
    def fixed_step(self) -> tuple[History, float] | None:
        """The fixed point's recorded step: its history and period (None if it fails)."""
        res = self.section.step(self.fixed_state, record=True)
        if not res.ok or res.history is None or not math.isfinite(res.step_period_s):
            return None
        return res.history, float(res.step_period_s)

    def step(self, state: FloatArray) -> tuple[FloatArray, History, float] | None:
        """Return the step from ``state`` linearised, or None when it must be integrated.

        Returns
        -------
        (next_state, history, period_s) or None
            z* + DG (z − z*) lifted to 12 numbers, and the fixed point's recorded step. None
            when ``state`` or its prediction lies outside the ``tol`` ball, or when the fixed
            point's own step fails.
        """
        z_star = self.section.restrict(self.fixed_state)
        scale = self.section.scale
        dz = self.section.restrict(state) - z_star
        if np.max(np.abs(dz) / scale) > self.tol:
            return None
        ahead = self.jacobian @ dz
        if np.max(np.abs(ahead) / scale) > self.tol or self.fixed_step is None:
            return None
        history, period_s = self.fixed_step
        return self.section.lift(z_star + ahead), history, period_s
