"""Leave-one-stance-out cross-validation of the roughness weight λ (issue 9, item 5).

Each stance is left out in turn; the foot is fitted to the others for every λ on the grid
(:func:`smoothing.factor`: one factorisation per fold gives θ(λ) for all λ), and predicts the
left-out stance once that stance's own offsets d_s, e_s are fitted to it (they are the
stance's, not the foot's: its rows are profiled, :class:`stacked.Problem`). The score is the
summed squared prediction error normal to the path over the folds.

Whatever is common to all stances — the foot — is what predicts a stance it has not seen;
what one stance's samples share (smooth, correlated keypoint error, a filter's ringing) does
not, so unlike GCV the rule cannot take correlated error for signal and choose λ → 0
(Opsomer, Wang and Yang 2001; Arlot and Celisse 2010, for CV on dependent data by blocks).
As in :func:`smoothing.choose`, the bounds ρ ≥ 0 active at the previous solve are held and the
rest of the problem is treated as unconstrained.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import LinAlgError, cho_factor, cho_solve, solve_triangular

from footdesign.fit import smoothing
from footdesign.fit.stacked import Problem

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

#: More stances than this are cross-validated in this many folds of stances (a long walk).
MAX_FOLDS = 10


def fold_error(problem: Problem, pen: FloatArray, free: NDArray[np.bool_], fold: list[int], *,
               weights: FloatArray, tangent: FloatArray) -> FloatArray:
    """Squared prediction error of the stances ``fold`` from the others, for each λ (m²).

    Parameters
    ----------
    problem : Problem
        The joint problem (:func:`stacked.build`).
    pen : (q, p) array
        Roughness rows at the joint width.
    free : (p,) bool array
        Columns not held at a bound.
    fold : list of int
        The stances left out.
    weights : (G,) array
        The λ grid.
    tangent : (n, 2) array
        Unit tangent of the model path at each sample: only the error normal to it counts,
        since re-assigning the left-out samples' foot angles would remove the rest.

    Returns
    -------
    (G,) array
    """
    cols = free
    held = np.zeros(problem.a.shape[0], dtype=bool)
    for s in fold:
        held[problem.rows_of[s]] = True
    b = problem.b
    a_t, b_t = problem.a[~held][:, cols], b[~held]
    r, mu, v = smoothing.factor(a_t, pen[:, cols])
    z = v.T @ solve_triangular(r, a_t.T @ b_t, trans="T", check_finite=False)
    shrink = 1.0 / (1.0 + weights[None, :] * mu[:, None])
    theta = solve_triangular(r, v @ (z[:, None] * shrink), check_finite=False)
    # the held stances' rows are profiled (:class:`stacked.Problem`): their own offsets are
    # refitted in the residual already
    resid = b[held][:, None] - problem.a[held][:, cols] @ theta
    normal = _normal(resid, np.flatnonzero(held), tangent)
    return np.asarray(np.sum(normal**2, axis=0))


def folds_of(stances: int) -> list[list[int]]:
    """Leave-one-stance-out up to ``MAX_FOLDS`` stances; beyond, stance s in fold s mod 10."""
    k = min(stances, MAX_FOLDS)
    return [list(range(f, stances, k)) for f in range(k)]


def one_standard_error(folds: FloatArray) -> int:
    """Index of the largest λ whose score is within one standard error of the minimum.

    The "one-standard-error rule" (Breiman et al. 1984, Hastie, Tibshirani and Friedman 2009,
    §7.10): CV(λ) is flat where the foot's roughness is below what the ankle path can see
    (h is ρ integrated twice), and its minimiser there is noise; the smoothest foot no worse
    than the best by the scores' own uncertainty, SE = √S · sd over the S folds, is taken.

    Parameters
    ----------
    folds : (S, G) array
        Each fold's squared prediction error on the λ grid (increasing λ).
    """
    total = folds.sum(axis=0)
    k = int(np.argmin(total))
    se = float(np.sqrt(folds.shape[0]) * np.std(folds[:, k], ddof=1))
    ok = np.flatnonzero(total <= total[k] + se)
    return int(ok.max())


def score(problem: Problem, pen: FloatArray, tangent: FloatArray, *,
          folds: list[list[int]] | None = None, weight: float | None = None) -> float:
    """Return a model's leave-one-stance-out score (m²): its merit.

    Parameters
    ----------
    problem, pen, tangent
        As in :func:`fold_error`.
    folds : list of list of int, optional
        The stances left out together (default :func:`folds_of`; a bootstrap replicate leaves
        out all copies of one original stance together, or a copy would predict itself).
    weight : float, optional
        λ held fixed (one solve per fold); default: the smallest score over the λ grid.
    """
    groups = folds if folds is not None else folds_of(problem.layout.stances)
    if weight is not None:
        return _fixed_score(problem, pen, groups, weight, tangent)
    free = np.ones(problem.a.shape[1], dtype=bool)
    weights = smoothing.weight_grid(problem.a, pen)
    errors = np.array([fold_error(problem, pen, free, f, weights=weights, tangent=tangent)
                       for f in groups])
    return float(errors.sum(axis=0).min())


def _fixed_score(problem: Problem, pen: FloatArray, folds: list[list[int]], weight: float,
                 tangent: FloatArray) -> float:
    """Return the squared prediction error normal to the path summed over ``folds``, one λ (m²).

    Each fold's normal equations are the full problem's less its held rows', with the ridge of
    :func:`smoothing.factor` (on the data part: a stance left out may leave a direction that
    only the ridge fixes, as in :func:`fold_error`). Where that downdate has lost its
    definiteness to rounding, the fold is solved from its kept rows
    (:func:`smoothing.solve_fixed`, by SVD if need be).
    """
    a, b = problem.a, problem.b
    gram, rough, rhs = a.T @ a, weight * (pen.T @ pen), a.T @ b
    total = 0.0
    for fold in folds:
        held = np.sort(np.concatenate([problem.rows_of[s] for s in fold]))
        a_h, b_h = a[held], b[held]
        m = gram - a_h.T @ a_h
        m.flat[::m.shape[0] + 1] += smoothing.RIDGE * np.trace(m) / m.shape[0]
        try:  # finite by construction: the checks are the solve's own cost again
            theta = cho_solve(cho_factor(m + rough, check_finite=False), rhs - a_h.T @ b_h,
                              check_finite=False)
        except LinAlgError:  # the downdate lost definiteness: solve the kept rows themselves
            kept = np.ones(b.shape[0], dtype=bool)
            kept[held] = False
            theta = smoothing.solve_fixed(a[kept], b[kept], pen, weight)
        resid = b_h - a_h @ theta
        total += float(np.sum(_normal(resid[:, None], held, tangent) ** 2))
    return total


#: A stance's transformed rows a_s, b_s and their normal equations a_sᵀa_s, a_sᵀb_s.
Block = tuple[FloatArray, FloatArray, FloatArray, FloatArray]


def stance_blocks(problem: Problem) -> list[Block]:
    """Return each stance's rows of ``problem`` and their normal equations (:data:`Block`)."""
    out = []
    for rows in problem.rows_of:
        a_s, b_s = problem.a[rows], problem.b[rows]
        out.append((a_s, b_s, a_s.T @ a_s, a_s.T @ b_s))
    return out


def resample_score(problem: Problem, blocks: list[Block], counts: dict[int, int], *,
                   pen: FloatArray, weight: float, tangent: FloatArray) -> float:
    """:func:`score` at λ = ``weight`` of a resample of the stances of ``problem`` (m²).

    The resample holds stance s ``counts[s]`` times, and each fold leaves out every copy of one
    stance (:func:`footdesign.fit.replicate.rechoose_edges`). A copy's rows are its stance's
    rows of ``problem`` (each stance's offsets are its own, :class:`stacked.Problem`), so a
    fold's normal equations are Σ_t c_t a_tᵀa_t over the other stances, summed directly (no
    downdate to lose definiteness) and solved for all folds at once, and its error is c_s times
    the stance's: the resample's problem is never built. ``tangent`` is (n, 2), at the samples
    of ``problem``. As :func:`_fixed_score` on the resample's own problem, to rounding; a fold
    whose solve is not finite is solved from its kept rows (:func:`smoothing.solve_fixed`).
    """
    held = sorted(counts)
    c = np.array([counts[s] for s in held], dtype=float)
    others = c[None, :] * (1.0 - np.eye(c.size))  # fold f keeps every stance but f
    gram = np.einsum("ft,tij->fij", others, np.array([blocks[t][2] for t in held]))
    rhs = others @ np.array([blocks[t][3] for t in held])
    p = gram.shape[1]
    ridge = smoothing.RIDGE * np.trace(gram, axis1=1, axis2=2) / p
    gram += ridge[:, None, None] * np.eye(p) + weight * (pen.T @ pen)
    theta = np.linalg.solve(gram, rhs[:, :, None])[:, :, 0]
    total = 0.0
    for f, s in enumerate(held):
        if not np.all(np.isfinite(theta[f])):
            kept = [t for t in held if t != s for _ in range(counts[t])]
            theta[f] = smoothing.solve_fixed(np.vstack([blocks[t][0] for t in kept]),
                                             np.concatenate([blocks[t][1] for t in kept]),
                                             pen, weight)
        resid = blocks[s][1] - blocks[s][0] @ theta[f]
        normal = _normal(resid[:, None], problem.rows_of[s], tangent)
        total += counts[s] * float(np.sum(normal**2))
    return total


def _normal(resid: FloatArray, rows: IntArray, tangent: FloatArray) -> FloatArray:
    """Residual components (k, G) normal to the path, from rows x (< n) then y (m)."""
    n = tangent.shape[0]
    x_rows, y_rows = rows < n, rows >= n
    t = tangent[rows[x_rows]]
    return np.asarray(resid[x_rows] * t[:, 1:] - resid[y_rows] * t[:, :1])


def choose(problem: Problem, pen: FloatArray, free: NDArray[np.bool_],
           tangent: FloatArray, folds: list[list[int]] | None = None) -> smoothing.Choice:
    """λ minimising the leave-one-stance-out score (needs S ≥ 2 stances).

    Parameters
    ----------
    problem : Problem
        The joint problem.
    pen : (q, p) array
        Roughness rows.
    free : (p,) bool array
        Columns not held at a bound.
    tangent : (n, 2) array
        Unit tangents of the model path at the samples (:func:`fold_error`).
    folds : list of list of int, optional
        The stances left out together (default :func:`folds_of`).

    Returns
    -------
    smoothing.Choice
        λ, the effective degrees of freedom df(λ) of the full fit and its residual sum of
        squares (linearised, m²).
    """
    a, p = problem.a[:, free], pen[:, free]
    weights = smoothing.weight_grid(a, p)
    groups = folds if folds is not None else folds_of(problem.layout.stances)
    errors = np.array([fold_error(problem, pen, free, f, weights=weights, tangent=tangent)
                       for f in groups])
    k = one_standard_error(errors)
    mu, z, bb = smoothing.spectrum(a, problem.b, p)
    f = 1.0 / (1.0 + weights[k] * mu)
    rss = max(bb - float(np.sum(z**2 * (2.0 * f - f**2))), 0.0)
    return smoothing.Choice(float(weights[k]), float(f.sum()), rss)
