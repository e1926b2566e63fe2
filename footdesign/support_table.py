"""The support function of a convex foot as a lookup table (paper Sec. IV.A, DESIGN §3).

A convex profile rotated by the foot angle γ touches the ground at the point C that maximises
x sin γ − y cos γ (Eq. 7); the ankle height is the support function

    h(γ) = C · u(γ),   u(γ) = (sin γ, −cos γ)                                   (Eq. 12)

and h + h″ = ρ(γ) ≥ 0 is the radius of curvature at C (zero while the foot pivots on an end
point, Sec. II.D). The table stores ρ at uniformly spaced nodes and treats it as piecewise
linear; between nodes h solves h″ + h = ρ *exactly*. The table therefore is the support function
of a genuine convex curve (ρ ≥ 0 everywhere), with h, h′ and h″ = ρ − h continuous, which is
what the constrained dynamics need. With s = γ − γ_k, m = (ρ_{k+1} − ρ_k)/Δ, A = h_k − ρ_k,
B = h′_k − m:

    h = ρ_k + m s + A cos s + B sin s,   h′ = m − A sin s + B cos s,   h″ = −A cos s − B sin s.

Outside the table's range the curvature is held at its end value (ρ constant), which keeps the
three functions continuous for an integrator that overshoots an event slightly.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

#: Default number of table cells over [−π/2, π/2] (0.05° a cell).
DEFAULT_CELLS = 3600


def uniform_grid(cells: int = DEFAULT_CELLS) -> FloatArray:
    """Return the ``cells + 1`` uniformly spaced foot angles covering [−π/2, π/2] (rad)."""
    return np.linspace(-0.5 * np.pi, 0.5 * np.pi, cells + 1)


def cell_moments(gamma_rad: FloatArray, rho_m: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Exact integrals of ρ(t)·cos t and ρ(t)·sin t over each cell, ρ linear in the cell.

    Parameters
    ----------
    gamma_rad : (N + 1,) array
        Node angles (rad), uniformly spaced.
    rho_m : (N + 1,) array
        Radius of curvature at the nodes (m).

    Returns
    -------
    cos_moment, sin_moment : (N,) arrays
        ∫ ρ cos t dt and ∫ ρ sin t dt over each cell (m).
    """
    g0, g1 = gamma_rad[:-1], gamma_rad[1:]
    d = g1 - g0
    slope = np.diff(rho_m) / d
    s0, s1, c0, c1 = np.sin(g0), np.sin(g1), np.cos(g0), np.cos(g1)
    # ∫ (ρ_k + m s) cos(g0 + s) ds and the same with sin, s from 0 to d.
    cos_m = rho_m[:-1] * (s1 - s0) + slope * (d * s1 + c1 - c0)
    sin_m = rho_m[:-1] * (c0 - c1) + slope * (-d * c1 + s1 - s0)
    return cos_m, sin_m


@dataclass(frozen=True, eq=False)
class SupportTable:
    """Support function h(γ) of a convex foot on a uniform grid of foot angles.

    Build it with :meth:`from_curvature`; the arrays are read-only.

    Attributes
    ----------
    gamma_rad : (N + 1,) array
        Uniformly spaced node angles covering [−π/2, π/2] (rad).
    rho_m : (N + 1,) array
        Radius of curvature ρ = h + h″ at the nodes (m), ≥ 0; linear between nodes.
    h_m, dh_m : (N + 1,) arrays
        h (ankle height above the ground, m) and h′ = dh/dγ (m/rad) at the nodes.
    arc_length_m : (N + 1,) array
        Arc length of the profile from the contact at γ₀ = −π/2, ∫ρ dγ (m, Eq. 10).
    ankle_x_m : (N + 1,) array
        ∫₀^γ h dγ: the ankle's ground x when rolling without slip, 0 at γ = 0 (m).
    """

    gamma_rad: FloatArray
    rho_m: FloatArray
    h_m: FloatArray
    dh_m: FloatArray
    arc_length_m: FloatArray
    ankle_x_m: FloatArray
    _cells: tuple[Any, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        """Validate shapes and freeze the arrays; prepare the scalar fast path."""
        n = self.gamma_rad.shape
        for name in ("rho_m", "h_m", "dh_m", "arc_length_m", "ankle_x_m"):
            arr = getattr(self, name)
            if arr.shape != n or not np.all(np.isfinite(arr)):
                raise ValueError(f"SupportTable.{name} must be finite with shape {n}")
        if n[0] < 2 or np.any(self.rho_m < 0.0):
            raise ValueError("SupportTable needs ≥ 2 nodes and ρ ≥ 0")
        for name in ("gamma_rad", "rho_m", "h_m", "dh_m", "arc_length_m", "ankle_x_m"):
            getattr(self, name).setflags(write=False)
        # The per-cell coefficients as arrays, built once: _locate indexes them on every
        # vectorised evaluation (each fit iteration calls it thousands of times).
        object.__setattr__(self, "_cells", self._cell_coefficients())

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_curvature(
        cls, gamma_rad: ArrayLike, rho_m: ArrayLike, start_xy_m: ArrayLike
    ) -> SupportTable:
        """Integrate h″ + h = ρ from the contact point at the first node.

        Parameters
        ----------
        gamma_rad : (N + 1,) array_like
            Uniformly spaced node angles from −π/2 to π/2 (rad).
        rho_m : (N + 1,) array_like
            Radius of curvature at the nodes (m), ≥ 0.
        start_xy_m : (2,) array_like
            The contact point at the first node in CS-2 (m): the heel pivot.

        Returns
        -------
        SupportTable
        """
        g = np.asarray(gamma_rad, dtype=float)
        rho = np.asarray(rho_m, dtype=float)
        x0, y0 = np.asarray(start_xy_m, dtype=float)
        cos_m, sin_m = cell_moments(g, rho)
        ic = np.concatenate([[0.0], np.cumsum(cos_m)])
        is_ = np.concatenate([[0.0], np.cumsum(sin_m)])
        sg, cg = np.sin(g), np.cos(g)
        # Contact point C(γ) = C₀ + ∫ ρ (cos t, sin t) dt; h = C·u, h′ = C·u′.
        cx, cy = x0 + ic, y0 + is_
        h = cx * sg - cy * cg
        dh = cx * cg + cy * sg
        arc = np.concatenate([[0.0], np.cumsum(0.5 * (rho[1:] + rho[:-1]) * np.diff(g))])
        ankle_x = arc - dh  # d/dγ (S − h′) = ρ − h″ = h
        ankle_x = ankle_x - np.interp(0.0, g, ankle_x)
        return cls(g, rho, h, dh, arc, ankle_x)

    def _cell_coefficients(self) -> tuple[Any, ...]:
        """Per-cell coefficients: g₀ (rad), Δ (rad), N, then the slope m (m/rad) and B (m)."""
        g, rho = self.gamma_rad, self.rho_m
        d = float(g[1] - g[0])
        slope = np.append(np.diff(rho) / d, 0.0)  # the last entry continues past the end
        b0 = self.dh_m[0]  # before the start: ρ held constant, slope 0
        return float(g[0]), d, len(g) - 1, slope, self.dh_m - slope, float(b0)

    @functools.cached_property
    def _scalar(self) -> tuple[Any, ...]:
        """Per-cell coefficients as Python lists for the float fast path, on first use.

        Only :meth:`support_scalar` (the dynamics' hot loop) needs them; the fit builds a
        table per solve and never calls it, so the conversion of the N + 1 entries is lazy.
        """
        g0, d, n, slope, b, b0 = self._cells
        return (g0, d, n, self.rho_m.tolist(), slope.tolist(),
                (self.h_m - self.rho_m).tolist(), b.tolist(), b0)

    # ------------------------------------------------------------------ evaluation
    def support_scalar(self, gamma_rad: float) -> tuple[float, float, float]:
        """Evaluate h, h′, h″ at one angle with ``math`` only (the dynamics' hot loop).

        Parameters
        ----------
        gamma_rad : float
            Foot angle (rad).

        Returns
        -------
        h_m, dh_m, d2h_m : float
            Ankle height (m) and its first and second derivatives per radian.
        """
        g0, d, n, rho, slope, a, b, b0 = self._scalar
        t = (gamma_rad - g0) / d
        if t < 0.0:
            k, s, m, bk = 0, gamma_rad - g0, 0.0, b0
        else:
            k = min(int(t), n)
            s = gamma_rad - (g0 + k * d)
            m, bk = slope[k], b[k]
        ak = a[k]
        c, sn = math.cos(s), math.sin(s)
        h2 = -ak * c - bk * sn
        return rho[k] + m * s - h2, m - ak * sn + bk * c, h2

    @overload
    def support(self, gamma_rad: float) -> tuple[float, float, float]: ...

    @overload
    def support(self, gamma_rad: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]: ...

    def support(self, gamma_rad: ArrayLike) -> tuple[Any, Any, Any]:
        """Evaluate h, h′, h″ (m, m/rad, m/rad²) for a float or an array of angles (rad)."""
        if isinstance(gamma_rad, float | int):
            return self.support_scalar(float(gamma_rad))
        return self._support_at(*self._locate(np.asarray(gamma_rad, dtype=float)))

    def support_and_arc(self, gamma_rad: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Return h (m), h′ (m/rad) and the arc length (m) at angles (rad), located once.

        The same numbers as :meth:`support` and :meth:`arc_length` (the projection's hot path).
        """
        k, s, m, b = self._locate(np.asarray(gamma_rad, dtype=float))
        h, dh, _ = self._support_at(k, s, m, b)
        return h, dh, self._arc_at(k, s, m)

    def _support_at(self, k: NDArray[np.intp], s: FloatArray, m: FloatArray,
                    b: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """h, h′, h″ from the cells located by :meth:`_locate`."""
        a = self.h_m[k] - self.rho_m[k]
        c, sn = np.cos(s), np.sin(s)
        h2 = -a * c - b * sn
        return self.rho_m[k] + m * s - h2, m - a * sn + b * c, h2

    def _arc_at(self, k: NDArray[np.intp], s: FloatArray, m: FloatArray) -> FloatArray:
        """Arc length from the cells located by :meth:`_locate` (m)."""
        return np.asarray(self.arc_length_m[k] + self.rho_m[k] * s + 0.5 * m * s * s)

    def _locate(self, g: FloatArray) -> tuple[NDArray[np.intp], FloatArray, FloatArray, FloatArray]:
        """Cell index, offset in the cell, curvature slope and B coefficient for each angle."""
        g0, d, n, slope_cells, b_cells, b0 = self._cells
        # truncation of the clipped cell coordinate: floor, then clip to [0, N], for t ≥ 0
        k = np.minimum(np.maximum((g - g0) / d, 0.0), n).astype(np.intp)
        s = g - (g0 + k * d)
        slope = slope_cells[k]
        b = b_cells[k]
        before = g < g0
        if before.any():
            slope = np.where(before, 0.0, slope)
            b = np.where(before, b0, b)
        return k, s, slope, b

    def contact_point(self, gamma_rad: ArrayLike) -> tuple[Any, Any]:
        """Contact point C in CS-2 (m) for foot angle(s) γ: C = h u + h′ u′ (Eq. 7)."""
        h, dh, _ = self.support(gamma_rad)
        sg, cg = np.sin(gamma_rad), np.cos(gamma_rad)
        return h * sg + dh * cg, -h * cg + dh * sg

    def arc_length(self, gamma_rad: ArrayLike) -> FloatArray:
        """Arc length from the contact at −π/2 to the contact at γ (m); exact for linear ρ."""
        k, s, m, _ = self._locate(np.asarray(gamma_rad, dtype=float))
        return self._arc_at(k, s, m)
