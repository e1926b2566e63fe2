"""Where the right-hand side is not smooth: the support table's nodes (DESIGN §3).

Between table nodes ρ(γ) is linear, so h, h′ and h″ are continuous but h‴ = ρ′ − h′ jumps at
every node where the slope of ρ changes (a fitted foot: its knots, and the edges of its heel
and toe pivots; a circle: none; ``foot_arrays`` flags them, ignoring rounding-level jumps).
The equations of motion contain h″ (the rolling ankle's acceleration), so their Jacobian jumps
there. A Runge–Kutta step across such a node loses its order: its error is O(h²) instead of
O(h⁶), the embedded estimate misjudges it, and the error
left over depends on where the node falls inside the step — a noise that moves discontinuously
with the start and stops Newton far above ``rtol`` (the noise floor of fitted feet,
:mod:`dynamics.analysis.map_noise`). The variational equations suffer more: their matrix Df
itself jumps, which a step across it integrates to first order only.

The integrator therefore lands a step on every such node that a step would cross
(:func:`node_fraction` finds the first crossing on the step's interpolant), so that each step
integrates a smooth piece. The foot angles in the right-hand side are γ₁ = θ (single and
double stance) and γ₂ = −ψ (double stance only: in single stance the swing foot appears only
in the heel-strike event function).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from dynamics.model.jit import njit

FloatArray = NDArray[np.float64]

#: A step starting this close to a node (rad) has landed on it (the landing is accurate to the
#: interpolant's error): the node is not crossed again.
LANDED_RAD = 1e-9
#: Plain steps (no sensitivities) aim at the next node by a Taylor prediction
#: (:func:`predicted_landing`) and count a node within this of a step's start or end (rad) as
#: landed on: the state's error from integrating past a kink by δ/γ̇ is ~ Δh‴ γ̇³ (δ/γ̇)³
#: (≈ 1e-18 at δ = 1e-6), while the sensitivities' would be first order in it (Df jumps), so
#: steps with them keep ``LANDED_RAD`` and the re-step.
PLAIN_LANDED_RAD = 1e-6


@njit(cache=True, error_model="numpy")
def cell_of(fh: FloatArray, gamma: float) -> int:
    """Index of the table cell holding γ: −1 before the first node, N past the last."""
    t = (gamma - fh[0]) / fh[1]
    if t < 0.0:
        return -1
    return min(int(t), int(fh[2]))


@njit(cache=True, error_model="numpy")
def first_kink(fh: FloatArray, fc: FloatArray, g0: float, g1: float) -> float:
    """Return the first kink node between foot angles g0 and g1 (either order); NaN if none.

    Parameters
    ----------
    fh, fc : ndarray
        Foot table (:func:`dynamics.model.constraints.foot_arrays`; ``fc[5]`` flags kinks).
    g0, g1 : float
        Foot angle at the start and the end of a step (rad).

    Returns
    -------
    float
        The node's angle γ_k = γ₀ + k Δ (rad), the one nearest g0.
    """
    c0, c1 = cell_of(fh, g0), cell_of(fh, g1)
    if c0 == c1:
        return math.nan
    step = 1 if c1 > c0 else -1
    c = c0
    while c != c1:
        node = max(c, c + step)  # the node between cells c and c + step
        if fc[5, node] != 0.0:
            return fh[0] + node * fh[1]
        c += step
    return math.nan


@njit(cache=True, error_model="numpy")
def crossing_fraction(y0: FloatArray, y1: FloatArray, f0h: tuple[FloatArray, FloatArray],
                      comp: tuple[int, float], target: float) -> float:
    """Fraction th ∈ (0, 1) where sign·y_comp crosses ``target`` on the cubic Hermite interpolant.

    ``f0h`` = (h f(y0), h f(y1)); ``comp`` = (component index, sign ±1). Bisection to 1e-13
    (the interpolant is monotone in the component over a step that crosses one node once).
    """
    i, sgn = comp
    d0, d1 = f0h[0][i], f0h[1][i]
    a, b = 0.0, 1.0
    ga = sgn * y0[i] - target
    for _ in range(60):
        th = 0.5 * (a + b)
        h00 = (1 + 2 * th) * (1 - th) ** 2
        h10 = th * (1 - th) ** 2
        h01 = th * th * (3 - 2 * th)
        h11 = th * th * (th - 1)
        gt = sgn * (h00 * y0[i] + h10 * d0 + h01 * y1[i] + h11 * d1) - target
        if (gt > 0.0) == (ga > 0.0):
            a, ga = th, gt
        else:
            b = th
        if b - a < 1e-13:
            break
    return b


@njit(cache=True, error_model="numpy")
def node_fraction(dsp: bool, fh: FloatArray, fc: FloatArray,
                  seg: tuple[FloatArray, FloatArray, FloatArray, FloatArray, float],
                  landed: tuple[float, float]) -> float:
    """Fraction of an accepted step at which it first crosses a kink of the foot; 2 if none.

    ``seg`` = (y0, y1, f0, f1, h) of the step (integrator states, :mod:`dynamics.model.phases`);
    γ₁ = θ = y[0] always, γ₂ = −ψ = −y[2] in double stance. ``landed`` = (start, end) (rad):
    a node within ``start`` of γ at the step's start has been landed on and is not crossed
    again; one within ``end`` of γ at its end counts as landed on by this step (0: none).
    """
    y0, y1, f0, f1, h = seg
    best = 2.0
    for idx, sgn in ((0, 1.0), (2, -1.0)):
        if idx == 2 and not dsp:
            continue
        g0, g1 = sgn * y0[idx], sgn * y1[idx]
        node = _next_kink(fh, fc, (g0, g1), landed[0])
        if math.isnan(node) or abs(node - g1) < landed[1]:
            continue
        th = crossing_fraction(y0, y1, (h * f0, h * f1), (idx, sgn), node)
        best = min(best, th)
    return best


@njit(cache=True, error_model="numpy")
def _next_kink(fh: FloatArray, fc: FloatArray, span: tuple[float, float], start: float
               ) -> float:
    """Return the first kink from γ₀ to γ₁ (``span``) not within ``start`` of γ₀ (NaN: none)."""
    g0, g1 = span
    node = first_kink(fh, fc, g0, g1)
    if not math.isnan(node) and abs(node - g0) < start:  # just short of a node landed on
        node = first_kink(fh, fc, node + math.copysign(2.0 * start, g1 - g0), g1)
    return node


@njit(cache=True, error_model="numpy")
def predicted_landing(dsp: bool, fh: FloatArray, fc: FloatArray,
                      start: tuple[FloatArray, FloatArray], h: float) -> float:
    """Time (s) to the first kink on the quadratic Taylor path γ + γ̇t + γ̈t²/2 within h; h if none.

    ``start`` = (y, f(y)) (integrator state and rate: γ̇₁ = f[0], γ̈₁ = f[4], γ₂ = −ψ from f[2],
    f[6]); nodes within ``PLAIN_LANDED_RAD`` of the start are landed on already.
    """
    y, f = start
    best = h
    for idx, sgn in ((0, 1.0), (2, -1.0)):
        if idx == 2 and not dsp:
            continue
        g0, v, a = sgn * y[idx], sgn * f[idx], sgn * f[idx + 4]
        node = _next_kink(fh, fc, (g0, g0 + v * h + 0.5 * a * h * h), PLAIN_LANDED_RAD)
        if math.isnan(node):
            continue
        d = node - g0
        disc = v * v + 2.0 * a * d
        if disc < 0.0 or v == 0.0:
            continue
        t = 2.0 * d / (v + math.copysign(math.sqrt(disc), v))  # the root nearest 0
        if 0.0 < t < best:
            best = t
    return best
