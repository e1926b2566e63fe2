"""Penalised regression splines (P-splines) for one stance; a smoothing rule that cannot vanish.

A cubic B-spline basis on normalised stance time τ ∈ [0, 1] with a difference penalty on its
coefficients (Eilers & Marx 1996): the fit minimises Σ wᵢ (yᵢ − ŷᵢ)² + λ ‖D c‖². The smoothing
weight λ minimises Mallows' C_p with the noise variance estimated independently of the fit
(σ² from the data's high-order differences, or from the rigid foot's residuals), so a noisy
signal can never select zero smoothing: each effective degree of freedom costs 2σ². Only λ
whose fit stays within its data's range (widened by the noise and the largest step between
samples) are chosen (`admissible`): where σ reads low C_p picks near-interpolation, which
swings metres off across a hole. Robustness comes from iteratively reweighted least squares
with Huber weights (scale σ).
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb

import numpy as np
from scipy.interpolate import BSpline

_MAD_TO_SD = 1.4826
_LOG_LAMBDAS = np.linspace(-6.0, 8.0, 57)  # λ grid (log10), relative to the scaled problem


@dataclass(frozen=True)
class SplineBasis:
    """A cubic B-spline basis on τ ∈ [0, 1] and its difference penalty.

    Attributes
    ----------
    knots : ndarray, shape (m + 4,)
        Clamped knot vector.
    difference : ndarray, shape (m − order, m)
        D, the coefficient differences penalised.
    """

    knots: np.ndarray
    difference: np.ndarray

    @property
    def penalty(self) -> np.ndarray:
        """DᵀD, shape (m, m)."""
        return self.difference.T @ self.difference

    def design(self, tau: np.ndarray) -> np.ndarray:
        """Return the (len(tau), m) design matrix at ``tau`` (clipped into [0, 1])."""
        x = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
        return np.asarray(BSpline.design_matrix(x, self.knots, 3).toarray())


def spline_basis(n_samples: int, penalty_order: int = 2, max_basis: int = 12) -> SplineBasis:
    """Build the basis for a stance of ``n_samples`` samples.

    Parameters
    ----------
    n_samples : int
        Samples in the stance (≥ 4).
    penalty_order : int
        Order of the coefficient differences penalised; as λ → ∞ the fit tends to a
        polynomial of degree ``penalty_order − 1``.
    max_basis : int
        Most basis functions (the penalty, not the basis size, sets the smoothness).

    Returns
    -------
    SplineBasis
    """
    m = int(min(max(n_samples - 1, 4), max_basis))
    inner = np.linspace(0.0, 1.0, m - 2)
    knots = np.concatenate([[0.0] * 3, inner, [1.0] * 3])
    d = np.diff(np.eye(m), n=penalty_order, axis=0)
    return SplineBasis(knots=knots, difference=d)


def difference_noise_sd(y: np.ndarray, order: int = 3) -> float:
    """Robust noise SD of a smooth signal from its ``order``-th differences.

    For white noise of SD σ the k-th difference has SD σ·√C(2k, k); a smooth signal sampled
    densely contributes little to it. NaN samples are skipped (differences over them dropped).

    Parameters
    ----------
    y : ndarray, shape (n,)
    order : int

    Returns
    -------
    float
        NaN when fewer than three differences are available.
    """
    return pooled_difference_noise_sd([y], order)[0]


def pooled_difference_noise_sd(series: list[np.ndarray], order: int = 3) -> tuple[float, int]:
    """`difference_noise_sd` of several signals sharing one noise SD; also the count used."""
    diffs = np.concatenate([np.diff(np.asarray(y, dtype=float), n=order) for y in series])
    diffs = diffs[np.isfinite(diffs)]
    if diffs.size < 3:
        return float("nan"), int(diffs.size)
    sd = _MAD_TO_SD * np.median(np.abs(diffs)) / np.sqrt(comb(2 * order, order))
    return float(sd), int(diffs.size)


@dataclass(frozen=True)
class SplineFit:
    """A weighted penalised fit.

    Attributes
    ----------
    coef : ndarray, shape (m,)
    lam : float
        The smoothing weight used.
    edf : float
        Effective degrees of freedom, trace of the hat matrix.
    weights : ndarray, shape (n,)
        Final weights (prior × robust), 0 where the sample was missing.
    """

    coef: np.ndarray
    lam: float
    edf: float
    weights: np.ndarray


def _solve(b: np.ndarray, y: np.ndarray, w: np.ndarray, lam: float, penalty: np.ndarray
           ) -> tuple[np.ndarray, float]:
    """Return (coef, edf) of the penalised weighted least-squares fit."""
    btw = b.T * w
    gram = btw @ b
    lhs = gram + lam * penalty + 1e-12 * np.trace(gram) * np.eye(len(gram))
    coef = np.linalg.solve(lhs, btw @ y)
    edf = float(np.trace(np.linalg.solve(lhs, gram)))
    return coef, edf


def lambda_grid(b: np.ndarray, w: np.ndarray, penalty: np.ndarray) -> np.ndarray:
    """Smoothing weights tried: 10⁻⁶…10⁸ × tr(BᵀWB) / tr(DᵀD), so the grid fits the problem."""
    scale = np.trace(b.T * w @ b) / max(float(np.trace(penalty)), 1e-300)
    return np.asarray(scale * 10.0**_LOG_LAMBDAS)


@dataclass(frozen=True)
class CpPath:
    """The penalised fits at every λ of a grid (Demmler–Reinsch), for choosing one.

    Attributes
    ----------
    fitted : ndarray, shape (n, L)
        The fit at every sample (seen or not) for each λ.
    cp : ndarray, shape (L,)
        C_p / σ² = Σ w r² / σ² + 2 edf.
    edf : ndarray, shape (L,)
        Effective degrees of freedom tr(H).
    """

    fitted: np.ndarray
    cp: np.ndarray
    edf: np.ndarray


def cp_path(b: np.ndarray, y: np.ndarray, w: np.ndarray, penalty: np.ndarray, *,
            sigma: float, lams: np.ndarray) -> CpPath:
    """Return C_p, edf and the fits at each smoothing weight of ``lams``.

    Every λ at once through the Demmler–Reinsch basis: with G = BᵀWB = LLᵀ and
    L⁻¹ P L⁻ᵀ = U S Uᵀ, the fit is B L⁻ᵀ U (I + λS)⁻¹ Uᵀ L⁻¹ BᵀWy and edf = Σ 1 / (1 + λ sᵢ).
    """
    gram = b.T * w @ b
    gram = gram + 1e-10 * max(float(np.trace(gram)), 1e-300) * np.eye(len(gram))
    chol = np.linalg.cholesky(gram)
    li_p = np.linalg.solve(chol, np.linalg.solve(chol, penalty).T)  # L⁻¹ P L⁻ᵀ (symmetric)
    s, u = np.linalg.eigh(0.5 * (li_p + li_p.T))
    s = np.clip(s, 0.0, None)
    z = u.T @ np.linalg.solve(chol, b.T @ (w * y))
    rows = b @ np.linalg.solve(chol.T, u)  # (n, m)
    shrink = 1.0 / (1.0 + np.outer(s, lams))  # (m, L)
    fitted = rows @ (shrink * z[:, None])  # (n, L)
    rss = np.sum(w[:, None] * (y[:, None] - fitted) ** 2, axis=0)
    edf = shrink.sum(axis=0)
    return CpPath(fitted=fitted, cp=np.asarray(rss / sigma**2 + 2.0 * edf), edf=edf)


def admissible(path: CpPath, y: np.ndarray, w: np.ndarray, sigma: float) -> np.ndarray:
    """Which λ of a `cp_path` give a fit that stays near its data, (L,) bool.

    At every sample (seen or not) the fit must lie within the range of the seen samples
    widened by 4 SDs of a typical one (σ / √median w) and by their largest step from one seen
    sample to the next: a curve through its samples leaves their range by less than that, and
    a smoothing fit's bias at an end is smaller. Where σ reads low (keypoints that err
    together, or errors that persist over frames, hide from both of its estimates) C_p picks
    near-interpolation, and across a hole or a down-weighted end such a fit swings far outside
    its data (0.5 m and 30 m on the real clip with a quarter of its frames dropped). The
    largest λ (the penalty's polynomial null space) is always admitted.
    """
    seen = w > 0
    ok = np.zeros(len(path.edf), dtype=bool)
    ok[-1] = True
    if not seen.any():
        return ok
    pad = 4.0 * sigma / np.sqrt(float(np.median(w[seen])))
    pad += float(np.max(np.abs(np.diff(y[seen])), initial=0.0))
    lo, hi = float(y[seen].min()) - pad, float(y[seen].max()) + pad
    inside = np.all((path.fitted >= lo) & (path.fitted <= hi), axis=0)
    return np.asarray(ok | inside)


def _choose_lambda(b: np.ndarray, y: np.ndarray, w: np.ndarray, penalty: np.ndarray,
                   sigma: float) -> float:
    """Return the admissible λ on the grid minimising C_p (`cp_path`, `admissible`)."""
    lams = lambda_grid(b, w, penalty)
    path = cp_path(b, y, w, penalty, sigma=sigma, lams=lams)
    cp = np.where(admissible(path, y, w, sigma), path.cp, np.inf)
    return float(lams[int(np.argmin(cp))])


def huber_weights(residual: np.ndarray, scale: float, k: float = 1.345) -> np.ndarray:
    """Huber IRLS weights min(1, k·scale / |r|) (1 where the residual is small)."""
    r = np.abs(residual) / max(scale, 1e-300)
    with np.errstate(divide="ignore"):
        return np.where(r > k, k / np.maximum(r, 1e-300), 1.0)


def robust_smooth(basis: SplineBasis, tau: np.ndarray, y: np.ndarray, w: np.ndarray,
                  sigma: float, *, iterations: int = 4, lam: float | None = None) -> SplineFit:
    """Fit a P-spline to ``y(τ)`` with Huber IRLS; λ by C_p at each pass unless given.

    Parameters
    ----------
    basis : SplineBasis
    tau : ndarray, shape (n,)
        Normalised stance time.
    y : ndarray, shape (n,)
        Samples, NaN where missing.
    w : ndarray, shape (n,)
        Prior weights (inverse variances relative to σ²): var(yᵢ) = σ² / wᵢ.
    sigma : float
        Noise SD of a unit-weight sample (same unit as y).
    iterations : int
        IRLS passes.
    lam : float, optional
        A fixed smoothing weight.

    Returns
    -------
    SplineFit
    """
    good = np.isfinite(y) & np.isfinite(w) & (w > 0)
    yy = np.where(good, y, 0.0)
    prior = np.where(good, w, 0.0)
    b = basis.design(tau)
    weights = prior.copy()
    sig = sigma if np.isfinite(sigma) and sigma > 0 else 1e-6
    coef, edf, chosen = np.zeros(b.shape[1]), 0.0, 0.0
    for _ in range(max(iterations, 1)):
        chosen = lam if lam is not None else _choose_lambda(b, yy, weights, basis.penalty, sig)
        coef, edf = _solve(b, yy, weights, chosen, basis.penalty)
        resid = (yy - b @ coef) * np.sqrt(prior)
        weights = prior * huber_weights(resid, sig)
    return SplineFit(coef=coef, lam=chosen, edf=edf, weights=weights)
