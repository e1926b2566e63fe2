"""The joint linear model of several stances rolling one foot (issue 9, item 5).

At fixed foot angles each stance's ankle is linear in the foot's unknowns (ρ knots, heel point
C₀: :mod:`footdesign.fit.basis`) and in its own offsets: a ground position d_s (x from the
stance's first sample is arbitrary) and a small height offset e_s (a ground line or scale a few
millimetres off for that stance). The offsets are profiled out (:class:`Problem`): θ =
(ρ₁..ρ_m, C₀x, C₀y) whatever the number of stances. The height offsets exist only with S ≥ 2
stances (with one stance e is C₀y) and carry a ridge prior e_s ~ N(0, σ_e²) (σ the noise
scale): the common part of the heights is the foot's, only each stance's departure from it
is an offset.

Rows are the samples' x then y equations, each scaled by √w_i, the robust weight of the sample
(:mod:`footdesign.fit.robust`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from footdesign.fit import basis

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

#: Foot columns besides the knots: heel point x and y.
FOOT_EXTRA = 2


@dataclass(frozen=True, eq=False)
class Layout:
    """Where the foot's unknowns sit in θ (the offsets are profiled out, see :class:`Problem`).

    Attributes
    ----------
    knots : int
        m, the curvature knots (columns 0..m−1; then C₀x, C₀y).
    stances : int
        S.
    heights : bool
        Whether the stances have height offsets e_s (S ≥ 2).
    """

    knots: int
    stances: int
    heights: bool

    @property
    def foot(self) -> int:
        """Columns of the foot: ρ knots, C₀x, C₀y."""
        return self.knots + FOOT_EXTRA

    @property
    def width(self) -> int:
        """Columns of θ (the foot's)."""
        return self.foot


@dataclass(frozen=True, eq=False)
class Problem:
    """The weighted joint least-squares problem at fixed foot angles, offsets profiled out.

    For stance s with weighted rows v = √w, the best ground offset for any foot is the
    weighted mean x residual, and the best height offset the mean y residual shrunk by its
    prior, e_s = vᵀr / (vᵀv + ρ²), ρ = σ/σ_e. Substituted, the objective of the stance's rows
    is rᵀ(I − α v vᵀ / vᵀv)² r with α = 1 for x and α = 1 − ρ / √(vᵀv + ρ²) for y (0 without
    height offsets): each stance's rows of A and b are transformed so, and the problem has
    the foot's columns only, whatever the number of stances (variable projection, Golub and
    Pereyra 1973).

    Attributes
    ----------
    a : (2n, p) array
        Transformed weighted x rows, then y rows.
    b : (2n,) array
        Transformed weighted data (m).
    rows_of : list of (k,) int arrays
        Per stance, its rows in ``a`` (x rows, then y rows).
    layout : Layout
    a_raw, b_raw : arrays
        The weighted rows before the transform (for the offsets of a solution).
    ridge : float
        ρ = σ / σ_e.
    root : (n,) array
        √w of each sample.
    """

    a: FloatArray
    b: FloatArray
    rows_of: list[IntArray]
    layout: Layout
    a_raw: FloatArray
    b_raw: FloatArray
    ridge: float
    root: FloatArray

    def offsets(self, theta: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Per-stance ground and height offsets (d_s, e_s) of the foot ``theta`` (m), (S,)."""
        n = self.root.size
        r = self.b_raw - self.a_raw @ theta
        d, e = np.zeros(self.layout.stances), np.zeros(self.layout.stances)
        for s, rows in enumerate(self.rows_of):
            mine = rows[rows < n]
            v = self.root[mine]
            d[s] = float(v @ r[mine]) / float(v @ v)
            if self.layout.heights:
                e[s] = float(v @ r[n + mine]) / (float(v @ v) + self.ridge**2)
        return d, e


def build(knots: basis.Knots, gamma_rad: FloatArray, xy_m: tuple[FloatArray, FloatArray],
          stance: IntArray, *, weights: FloatArray, ridge: float,
          design: tuple[FloatArray, FloatArray] | None = None) -> Problem:
    """Assemble the weighted joint problem, each stance's offsets profiled out.

    Parameters
    ----------
    knots : basis.Knots
        The m curvature knots.
    gamma_rad : (n,) array
        Foot angle of each sample (rad).
    xy_m : ((n,), (n,)) arrays
        Measured ankle x (from each stance's first sample) and height (m).
    stance : (n,) int array
        Stance of each sample, 0..S−1.
    weights : (n,) array
        Robust weights w_i in (0, 1].
    ridge : float
        ρ = σ / σ_e, the height-offset prior's weight.
    design : ((n, m + 3), (n, m + 3)) arrays, optional
        :func:`basis.design` of ``knots`` at ``gamma_rad``, when already computed.

    Returns
    -------
    Problem
    """
    n_st = int(stance.max()) + 1
    layout = Layout(knots.index.size, n_st, n_st >= 2)
    ax, ay = design if design is not None else basis.design(knots, gamma_rad)
    root = np.sqrt(weights)
    a_raw = np.vstack([ax[:, :layout.foot], ay[:, :layout.foot]]) * np.concatenate(
        [root, root])[:, None]
    b_raw = np.concatenate([xy_m[0] * root, xy_m[1] * root])
    a, b = a_raw.copy(), b_raw.copy()
    n = gamma_rad.size
    rows_of = []
    for s in range(n_st):
        mine = np.flatnonzero(stance == s)
        v = root[mine]
        vv = float(v @ v)
        alpha_y = 1.0 - ridge / np.sqrt(vv + ridge**2) if layout.heights else 0.0
        for rows, alpha in ((_rows(mine, 0), 1.0), (_rows(mine, n), alpha_y)):
            a[rows] -= alpha * np.outer(v, v @ a_raw[rows]) / vv
            b[rows] -= alpha * v * float(v @ b_raw[rows]) / vv
        rows_of.append(np.concatenate([mine, n + mine]).astype(np.intp))
    return Problem(a, b, rows_of, layout, a_raw, b_raw, ridge, root)


def _rows(mine: IntArray, shift: int) -> slice | IntArray:
    """Return the rows ``mine + shift``: a slice when consecutive (a view, the same values)."""
    if mine.size and int(mine[-1]) - int(mine[0]) == mine.size - 1:
        return slice(int(mine[0]) + shift, int(mine[-1]) + shift + 1)
    return mine + shift


def roughness_rows(knots: basis.Knots, layout: Layout, rolling: NDArray[np.bool_] | None,
                   order: int) -> FloatArray:
    """Return the curvature roughness rows (:func:`basis.roughness`) at the joint width."""
    pen = basis.roughness(knots, rolling=rolling, order=order)
    out = np.zeros((pen.shape[0], layout.width))
    out[:, :layout.foot] = pen[:, :layout.foot]
    return out


def end_rows(knots: basis.Knots, layout: Layout) -> FloatArray:
    """Heights of the heel and toe above the ankle (:func:`basis.end_heights`), joint width."""
    ends = basis.end_heights(knots)
    out = np.zeros((2, layout.width))
    out[:, :layout.foot] = ends[:, :layout.foot]
    return out


def foot_theta(theta: FloatArray, layout: Layout) -> FloatArray:
    """θ of the foot alone in :func:`basis.table_from`'s layout (ground offset 0)."""
    return np.concatenate([theta[:layout.foot], [0.0]])
