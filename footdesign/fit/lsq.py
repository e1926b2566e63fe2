"""Constrained linear least squares for the foot at fixed foot angles (convexity ρ ≥ 0).

Minimises ‖A θ − b‖² + λ ‖L θ‖² subject to ρ ≥ 0 at every knot (:mod:`footdesign.fit.basis`),
with A the ankle's ground x and height rows of all samples, b the measured path, and λ chosen
by :mod:`footdesign.fit.smoothing` on the columns left free by the bounds active at the previous
solve. Since ρ is piecewise linear between knots, ρ ≥ 0 at the knots is ρ ≥ 0 everywhere: the
fitted foot is convex by construction.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import cholesky, qr, solve_triangular
from scipy.optimize import nnls

from footdesign.fit import basis, smoothing
from footdesign.fit.bvls import bounded_lstsq, partition
from footdesign.fit.noise import Smoothing

FloatArray = NDArray[np.float64]

#: Relative weight of the row holding the toe at the ankle's height when both ends are held.
HELD_WEIGHT = 1e4


@dataclass(frozen=True, eq=False)
class CurvatureFit:
    """One solve at fixed foot angles.

    Attributes
    ----------
    knots : basis.Knots
        The knots used.
    theta : (m + 3,) array
        ρ at the knots (m, ≥ 0), heel point C₀ (m), ground offset d (m).
    choice : smoothing.Choice
        The roughness weight and its effective degrees of freedom.
    """

    knots: basis.Knots
    theta: FloatArray
    choice: smoothing.Choice

    @property
    def active(self) -> NDArray[np.bool_]:
        """Knots where ρ sits on its bound 0, shape (m,)."""
        m = self.knots.index.size
        return np.asarray(self.theta[:m] <= 0.0)


def fit_curvature(
    knots: basis.Knots,
    gamma_rad: FloatArray,
    xy_m: tuple[FloatArray, FloatArray],
    *,
    smooth: Smoothing,
    active: NDArray[np.bool_] | None = None,
    fixed: smoothing.Choice | None = None,
) -> CurvatureFit:
    """Fit ρ ≥ 0, C₀ and d to the path at the given foot angles.

    Parameters
    ----------
    knots : basis.Knots
        Curvature knots covering the angles.
    gamma_rad : (n,) array
        Foot angle of each sample (rad).
    xy_m : ((n,), (n,)) arrays
        Measured ankle x and y (m).
    smooth : Smoothing
        The rule, the samples' noise SDs and the penalty order (:mod:`footdesign.fit.noise`).
    active : (m,) bool array, optional
        Knots held at ρ = 0 while λ is chosen (the previous solve's active set).
    fixed : smoothing.Choice, optional
        Use this weight instead of choosing one (once the foot angles have settled).

    Returns
    -------
    CurvatureFit
    """
    ax, ay = basis.design(knots, gamma_rad)
    a = np.vstack([ax, ay])
    b = np.concatenate(xy_m)
    m = knots.index.size
    free = np.ones(m + basis.EXTRA, dtype=bool)
    if active is not None and active.shape == (m,) and not active.all():
        free[:m] = ~active
    pen = basis.roughness(knots, rolling=rolling_span(free[:m]), order=smooth.order)
    choice = fixed or smoothing.choose(a[:, free], b, pen[:, free], rule=smooth.rule,
                                       samples=gamma_rad.size, target_m2=smooth.target_m2)
    theta = below_ankle(a, b, pen, choice.weight, basis.end_heights(knots), m=m)
    return CurvatureFit(knots, theta, choice)


def rolling_span(positive: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """Knots from the first to the last with ρ > 0: the sole between its heel and toe edges.

    Zero-curvature knots inside are corners of the sole, not its ends, and stay penalised.
    """
    idx = np.flatnonzero(positive)
    span = np.zeros_like(positive)
    if idx.size:
        span[idx[0]:idx[-1] + 1] = True
    return span


def below_ankle(a: FloatArray, b: FloatArray, pen: FloatArray, weight: float,
                ends: FloatArray, *, m: int, rho_max_m: float = np.inf,
                rho_guess_m: FloatArray | None = None) -> FloatArray:
    """Solve the penalised problem with ρ ≥ 0 and the sole's heel and toe at or below the ankle.

    CS-2 puts the sole below the ankle (``FootProfile.from_csv`` rejects points above it), and
    the sole's highest points are its ends (:func:`basis.end_heights`). If the solve with ρ ≥ 0
    alone puts an end above the ankle, that end is held at the ankle's height (an active
    inequality of a convex problem), eliminating C₀y: C₀y = 0 for the heel, C₀y = −wᵀρ for the
    toe; both at once add wᵀρ = 0 as a heavily weighted row.

    ``rho_max_m`` bounds ρ above too (the joint fit's largest sole radius). The columns are
    θ = (ρ at the m knots, C₀x, C₀y, then any free columns: ground offsets);
    ``ends`` has a's width (:func:`basis.end_heights`, zero-padded for extra columns). ``a``
    may have rows beyond ``b``'s (taken with zero data: ridge rows of a joint fit).
    ``rho_guess_m``: ρ at the knots of a similar problem's solution (m, (m,): the alternation's
    last foot), whose bounds active are tried first (:func:`footdesign.fit.bvls.bounded_lstsq`).
    """
    guess = partition(rho_guess_m, rho_max_m) if rho_guess_m is not None else None
    theta = _bounded(a, b, pen, weight, m, t=np.eye(a.shape[1]), rho_max_m=rho_max_m,
                     guess=guess)
    high = ends @ theta > 0.0
    if not high.any():
        return theta
    for active in ([high[0], high[1]], [True, True]):
        t = _end_transform(ends, active[0], active[1], m)
        rows = np.vstack([a, HELD_WEIGHT * np.sqrt(np.trace(a.T @ a)) * ends[1:]]
                         ) if all(active) else a
        theta = t @ _bounded(rows, b, pen, weight, m, t=t, rho_max_m=rho_max_m, guess=guess)
        if np.all(ends @ theta <= 1e-9):
            break
    return theta


def _end_transform(ends: FloatArray, heel: bool, toe: bool, m: int) -> FloatArray:
    """θ = T φ with C₀y eliminated: 0 (heel held, or both) or −wᵀρ (toe held), (p, p − 1)."""
    p = ends.shape[1]
    t = np.delete(np.eye(p), m + 1, axis=1)
    if toe and not heel:
        t[m + 1, :m] = -ends[1, :m]
    return t


def _bounded(a: FloatArray, b: FloatArray, pen: FloatArray, weight: float, m: int, *,
             t: FloatArray, rho_max_m: float = np.inf,
             guess: NDArray[np.int8] | None = None) -> FloatArray:
    """Solve the penalised problem in φ (θ = T φ, T keeping ρ's columns) with ρ ≥ 0, rest free.

    The free columns are eliminated by a QR factorisation with them first,
    [A_c A_ρ] = Q [[R_cc, R_cρ], [0, R_ρρ]]: for any ρ the best (C₀, d) zeroes the first block,
    so ρ solves the non-negative least squares min ‖R_ρρ ρ − q₂‖ (Lawson–Hanson) and
    R_cc c = q₁ − R_cρ ρ gives the rest. ``a`` may have rows beyond ``b``'s data rows, which
    are then taken with zero data. ``guess``: the bounds expected active on ρ (a bounded ρ).
    """
    a, pen = a @ t, pen @ t
    b = np.concatenate([b, np.zeros(a.shape[0] - b.size)])
    e = t.shape[1] - m
    rows = np.vstack([a, np.sqrt(weight) * pen])
    rhs = np.concatenate([b, np.zeros(pen.shape[0])])
    start = smoothing.solve_fixed(a, b, pen, weight)
    if np.all(start[:m] >= 0.0) and np.all(start[:m] <= rho_max_m):
        return start
    order = np.concatenate([np.arange(m, m + e), np.arange(m)])
    rows = rows[:, order]
    root = _square_root(rows)
    q, r = qr(root, mode="economic")
    qb = q.T @ solve_triangular(root, rows.T @ rhs, trans="T")
    if np.isfinite(rho_max_m):
        rho = bounded_lstsq(r[e:, e:], qb[e:], rho_max_m, guess)
    else:
        rho, _ = nnls(r[e:, e:], qb[e:], maxiter=50 * m)
    c = solve_triangular(r[:e, :e], qb[:e] - r[:e, e:] @ rho)
    return np.concatenate([rho, c])


def _square_root(rows: FloatArray) -> FloatArray:
    """Upper-triangular R with RᵀR = rowsᵀrows (p × p): the same least squares, fewer rows."""
    gram = rows.T @ rows
    gram[np.diag_indices_from(gram)] += smoothing.RIDGE * np.trace(gram) / gram.shape[0]
    return np.asarray(cholesky(gram, lower=False))
