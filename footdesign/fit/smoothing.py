"""Choosing the roughness weight λ of the curvature least squares (Tikhonov regularisation).

At fixed foot angles the fit minimises ‖A θ − b‖² + λ ‖L θ‖² over θ with ρ ≥ 0. The bounds that
are active (ρ = 0 where the foot pivots) are held fixed; on the free columns F the solution is
linear in b, θ_F = (M + λP)⁻¹ Aᵀ_F b with M = Aᵀ_F A_F, P = Lᵀ_F L_F, and one Cholesky factor
M = RᵀR plus one symmetric eigendecomposition R⁻ᵀ P R⁻¹ = V diag(μ) Vᵀ give, for every λ,

    df(λ)  = Σ_k 1 / (1 + λ μ_k)                                   (trace of the hat matrix)
    RSS(λ) = ‖b‖² − Σ_k z_k² (2 / (1 + λ μ_k) − 1 / (1 + λ μ_k)²),   z = Vᵀ R⁻ᵀ Aᵀ_F b.

Two rules (Hansen, *Rank-deficient and discrete ill-posed problems*, 1998, ch. 7):

* ``gcv``: minimise RSS / (n − df)² (Wahba 1977). The residual has 2n components, but the n
  foot angles are fitted too (they absorb the tangential ones), so the degrees of freedom left
  are n − df; the factor n / 2n does not move the minimiser.
* ``discrepancy``: the largest λ with RSS(λ) ≤ Σ σ_i² (Morozov), σ_i the noise SD of sample i
  normal to the path (:mod:`footdesign.fit.noise`; n σ̂² for white noise) — at the solution the
  residual normal to the path is at the noise level.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import LinAlgError, cho_factor, cho_solve, eigh, lstsq, solve_triangular

FloatArray = NDArray[np.float64]

#: log10 of λ relative to tr(M) / tr(P), searched on a grid of this many points.
LOG_RANGE = (-14.0, 4.0)
GRID_POINTS = 181
#: Relative ridge that keeps the Cholesky factor of M defined when a column is nearly dependent.
RIDGE = 1e-13


@dataclass(frozen=True)
class Choice:
    """The weight chosen and what it implies.

    Attributes
    ----------
    weight : float
        λ (units of ‖Aθ‖² / ‖Lθ‖²).
    dof : float
        Effective number of fitted parameters, df(λ).
    rss_m2 : float
        Residual sum of squares at λ, linearised at the current foot angles (m²).
    """

    weight: float
    dof: float
    rss_m2: float


def factor(a: FloatArray, pen: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Cholesky factor R of AᵀA and the eigenpairs of R⁻ᵀ PᵀP R⁻¹ (the problem's spectrum).

    Returns
    -------
    r : (f, f) upper-triangular array
    mu : (f,) array
        Eigenvalues μ_k ≥ 0.
    v : (f, f) array
        Eigenvectors; θ(λ) = R⁻¹ V diag(1 / (1 + λμ)) Vᵀ R⁻ᵀ Aᵀb.
    """
    m = a.T @ a
    m[np.diag_indices_from(m)] += RIDGE * np.trace(m) / m.shape[0]
    p = pen.T @ pen
    r = np.triu(cho_factor(m, lower=False, check_finite=False)[0])
    w = solve_triangular(r, solve_triangular(r, p, trans="T", check_finite=False).T,
                         trans="T", check_finite=False)
    mu, v = eigh(0.5 * (w + w.T), check_finite=False)
    return r, np.maximum(mu, 0.0), v


def spectrum(a: FloatArray, b: FloatArray,
             pen: FloatArray) -> tuple[FloatArray, FloatArray, float]:
    """Eigenvalues μ, projected data z and ‖b‖² of the free-column problem."""
    r, mu, v = factor(a, pen)
    z = v.T @ solve_triangular(r, a.T @ b, trans="T")
    return mu, z, float(b @ b)


def weight_grid(a: FloatArray, pen: FloatArray) -> FloatArray:
    """Return the λ grid: ``GRID_POINTS`` over ``LOG_RANGE`` decades × tr(AᵀA) / tr(PᵀP)."""
    tp = float(np.trace(pen.T @ pen))
    scale = float(np.trace(a.T @ a)) / tp if tp > 0.0 else 1.0
    return np.asarray(scale * np.logspace(*LOG_RANGE, GRID_POINTS))


def curves(a: FloatArray, b: FloatArray,
           pen: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """RSS(λ) and df(λ) on the λ grid for the free columns.

    Parameters
    ----------
    a : (k, f) array
        Free columns of the design matrix.
    b : (k,) array
        Data (m).
    pen : (q, f) array
        Free columns of the roughness rows.

    Returns
    -------
    weights, rss_m2, dof : (GRID_POINTS,) arrays
    """
    mu, z, bb = spectrum(a, b, pen)
    weights = weight_grid(a, pen)
    f = 1.0 / (1.0 + weights[:, None] * mu[None, :])
    rss = bb - (z**2 * (2.0 * f - f**2)).sum(axis=1)
    return weights, np.maximum(rss, 0.0), f.sum(axis=1)


def choose(a: FloatArray, b: FloatArray, pen: FloatArray, *, rule: str, samples: int,
           target_m2: float) -> Choice:
    """Choose λ by ``rule`` (``gcv`` or ``discrepancy``) for the free-column problem.

    Parameters
    ----------
    a, b, pen
        As in :func:`curves`.
    rule : str
        ``"gcv"`` or ``"discrepancy"``.
    samples : int
        n, the number of path samples.
    target_m2 : float
        Discrepancy level Σ σ_i² (m²), used by ``discrepancy``.

    Returns
    -------
    Choice
    """
    weights, rss, dof = curves(a, b, pen)
    if rule == "gcv":
        left = samples - dof
        score = np.where(left > 0.5, rss / np.maximum(left, 0.5) ** 2, np.inf)
        k = int(np.argmin(score))
    else:
        ok = np.flatnonzero(rss <= target_m2)
        k = int(ok[-1]) if ok.size else 0
    return Choice(float(weights[k]), float(dof[k]), float(rss[k]))


def solve_fixed(a: FloatArray, b: FloatArray, pen: FloatArray, weight: float) -> FloatArray:
    """Unconstrained minimiser of ‖aθ − b‖² + λ‖pen θ‖² (normal equations, Cholesky)."""
    m = a.T @ a + weight * (pen.T @ pen)
    ridge = RIDGE * np.trace(m) / m.shape[0]
    m[np.diag_indices_from(m)] += ridge
    try:
        return np.asarray(cho_solve(cho_factor(m), a.T @ b), dtype=float)
    except LinAlgError:
        return solve_stacked(a, b, pen, weight, ridge)


def solve_stacked(a: FloatArray, b: FloatArray, pen: FloatArray, weight: float,
                  ridge: float) -> FloatArray:
    """:func:`solve_fixed`'s minimiser (with its ridge) from the stacked rows, by SVD.

    The normal equations square the condition number; where rounding has cost them their
    definiteness (a bootstrap replicate fitted to one distinct stance: the other stances'
    offsets and the foot's unpenalised directions are then fixed by the ridge alone), the
    least-squares problem [A; √λ L; √ridge I] θ ≈ [b; 0; 0] itself is still well posed.
    """
    rows = np.vstack([a, np.sqrt(weight) * pen, np.sqrt(ridge) * np.eye(a.shape[1])])
    rhs = np.concatenate([b, np.zeros(rows.shape[0] - b.shape[0])])
    return np.asarray(lstsq(rows, rhs, check_finite=False)[0], dtype=float)
