"""Anderson acceleration of a slowly contracting fixed-point iteration, with its stopping rule.

Once the joint fit's knots, weights and λ are frozen, each alternation x ↦ F(x) (solve the
foot at the foot angles x, project every sample on its path, re-orient) is a fixed-point map
that can contract by as little as ≈ 0.993 per iteration (a stance's samples sliding along a
heel or toe pivot's arc with its ground offset: a nearly flat direction). A step test then
stops far from the fixed point: the distance left is ‖F(x) − x‖ / (1 − ρ), ρ the map's
contraction. Anderson's type-II mixing (Walker & Ni 2011, SIAM J. Numer. Anal. 49(4)) takes
the combination of the last ``depth`` values of F whose residual is least; the remaining
distance is estimated with ρ from secants of the same history.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: Largest contraction estimate used (a larger ratio is no contraction to trust).
MAX_CONTRACTION = 0.999
#: History cleared when a residual grows past this multiple of the least one seen since.
RESTART_GROWTH = 2.0


@dataclass
class History:
    """The last iterates x_k and map values F(x_k) of one fixed-point iteration."""

    depth: int = 5
    xs: list[FloatArray] = field(default_factory=list)
    fs: list[FloatArray] = field(default_factory=list)
    best: float = np.inf


def contraction(history: History) -> float:
    """Secant estimate of the map's contraction ρ: max ‖ΔF‖₂ / ‖Δx‖₂ over the history.

    Returns ``MAX_CONTRACTION`` with fewer than two entries or a ratio at or above it.
    """
    ratios = []
    for k in range(1, len(history.xs)):
        dx = float(np.linalg.norm(history.xs[k] - history.xs[k - 1]))
        df = float(np.linalg.norm(history.fs[k] - history.fs[k - 1]))
        if dx > 0.0:
            ratios.append(df / dx)
    return min(max(ratios, default=MAX_CONTRACTION), MAX_CONTRACTION)


def remaining(history: History) -> float:
    """Estimated distance (∞-norm) of the last F(x) from the fixed point: ‖F(x) − x‖ ρ / (1 − ρ).

    F(x) − x* = J (x − x*) and ‖x − x*‖ ≤ ‖F(x) − x‖ / (1 − ρ).
    """
    if not history.xs:
        return np.inf
    rho = contraction(history)
    return float(np.max(np.abs(history.fs[-1] - history.xs[-1]))) * rho / (1.0 - rho)


def full(history: History) -> bool:
    """Whether the history holds ``depth`` + 1 iterates (``depth`` secants)."""
    return len(history.xs) > history.depth


def record(history: History, x: FloatArray, fx: FloatArray) -> None:
    """Add the iterate ``x`` (n,) and its map value ``fx`` (n,); restart on a residual's growth."""
    size = float(np.max(np.abs(fx - x)))
    if size > RESTART_GROWTH * history.best:
        history.xs, history.fs, history.best = [], [], np.inf
    history.best = min(history.best, size)
    history.xs.append(np.array(x, dtype=float))
    history.fs.append(np.array(fx, dtype=float))
    del history.xs[:-(history.depth + 1)], history.fs[:-(history.depth + 1)]


def next_iterate(history: History) -> FloatArray:
    """Anderson's next iterate (n,) from the recorded history (type II, least-squares mixing).

    With residuals r_k = F(x_k) − x_k, the coefficients c minimise ‖r_k − ΔR c‖₂ and the next
    iterate is F(x_k) − ΔF c (ΔR, ΔF: differences of consecutive residuals and map values).
    With one entry this is the plain iteration F(x_k).
    """
    fx, r = history.fs[-1], history.fs[-1] - history.xs[-1]
    if len(history.xs) < 2:
        return fx.copy()
    res = np.array([f - x for f, x in zip(history.fs, history.xs, strict=True)])
    d_r = np.diff(res, axis=0).T
    d_f = np.diff(np.array(history.fs), axis=0).T
    c = np.linalg.lstsq(d_r, r, rcond=1e-10)[0]
    return np.asarray(fx - d_f @ c)
