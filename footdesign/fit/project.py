"""Re-assigning foot angles: the orthogonal projection of each sample onto the model's path.

For a foot (support table) and ground offset d the rolling ankle traces
A(γ) = (d + S(γ) − h′(γ), h(γ)) with A′(γ) = (h, h′) (DESIGN §3: dx/dγ = h, dy/dγ = h′). The
foot angle of sample p is the γ minimising ‖A(γ) − p‖², found by Gauss–Newton,

    γ ← γ + (p − A(γ)) · A′(γ) / ‖A′(γ)‖²,

which converges quickly from the previous assignment because ‖A′‖ ≥ h = y > 0.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from footdesign.support_table import SupportTable

FloatArray = NDArray[np.float64]

#: Largest Gauss–Newton step (rad) and the number of steps.
MAX_STEP_RAD = 0.05
STEPS = 8
#: Steps stop early once none moves an angle by more than this (rad; 1e-4 mm at 0.1 m).
SETTLED_RAD = 1e-9


def clamp(x: FloatArray, lo: float, hi: float) -> FloatArray:
    """Return ``np.clip(x, lo, hi)`` for lo ≤ hi, without its per-call overhead (same values)."""
    return np.asarray(np.minimum(np.maximum(x, lo), hi))


def model_path(table: SupportTable, offset_m: float,
               gamma_rad: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Model ankle position and velocity per unit γ at the given angles.

    Returns
    -------
    x_m, y_m, dx_m, dy_m : (n,) arrays
        A(γ) (m) and A′(γ) = (h, h′) (m/rad).
    """
    h, dh, arc = table.support_and_arc(gamma_rad)
    x = offset_m + arc - dh
    return x, h, h, dh


def project(table: SupportTable, offset_m: float, xy_m: tuple[FloatArray, FloatArray],
            gamma_rad: FloatArray) -> FloatArray:
    """Foot angles of the samples' nearest points on the model path (rad), within ±π/2.

    Parameters
    ----------
    table : SupportTable
        The foot.
    offset_m : float
        Ground offset d of the path (m).
    xy_m : ((n,), (n,)) arrays
        Measured ankle x, y (m).
    gamma_rad : (n,) array
        Starting angles (rad).

    Returns
    -------
    (n,) array
    """
    g = gamma_rad.copy()
    for _ in range(STEPS):
        x, y, dx, dy = model_path(table, offset_m, g)
        step = ((xy_m[0] - x) * dx + (xy_m[1] - y) * dy) / np.maximum(dx * dx + dy * dy, 1e-12)
        g = clamp(g + clamp(step, -MAX_STEP_RAD, MAX_STEP_RAD), -0.5 * math.pi, 0.5 * math.pi)
        if np.max(np.abs(step)) < SETTLED_RAD:
            break
    return g


def distances(table: SupportTable, offset_m: float, xy_m: tuple[FloatArray, FloatArray],
              gamma_rad: FloatArray) -> FloatArray:
    """Distance of each sample from the model ankle at its foot angle (m), shape (n,)."""
    x, y, _, _ = model_path(table, offset_m, gamma_rad)
    return np.asarray(np.hypot(xy_m[0] - x, xy_m[1] - y))
