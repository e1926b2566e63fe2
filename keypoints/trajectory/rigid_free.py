"""The free rigid-foot fit of one stance: shape, foot angle and ankle as P-splines in time.

Alternates (``passes`` times): the body-frame shape from the current pose (per-coordinate medians
in the first pass, least-squares means after), the foot angle from per-frame weighted Procrustes
angles smoothed with weights equal to their rotational inertia (the angle's inverse variance in
units of the keypoint noise), and the ankle from every keypoint's estimate pₖ − R(γ) dₖ
smoothed with weights equal to the keypoints seen. The keypoint noise σ is re-estimated from the
rigid residuals each pass and sets both the C_p smoothing and the Huber weights.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from keypoints.trajectory import rigid_pose as rp
from keypoints.trajectory.rigid_spline import (
    SplineBasis,
    SplineFit,
    difference_noise_sd,
    huber_weights,
    robust_smooth,
    spline_basis,
)

MIN_SEEN = 4


@dataclass(frozen=True)
class FreeFit:
    """One stance's free rigid fit (foot-angle gauge of its first pass).

    Attributes
    ----------
    ankle_m : ndarray, shape (n, 2)
    gamma_rad : ndarray, shape (n,)
    shape_m : ndarray, shape (K, 2)
    sigma_m : float
        Keypoint noise SD (robust, corrected for the fitted degrees of freedom).
    weights : ndarray, shape (n, K)
        Prior × final Huber weights.
    basis : SplineBasis
        The foot angle's and the ankle's basis.
    gamma_fit : SplineFit
    edf : float
        Effective parameters of the fit (angle, both ankle coordinates, shape).
    """

    ankle_m: np.ndarray
    gamma_rad: np.ndarray
    shape_m: np.ndarray
    sigma_m: float
    weights: np.ndarray
    basis: SplineBasis
    gamma_fit: SplineFit
    edf: float


def smooth_xy(basis: SplineBasis, tau: np.ndarray, xy: np.ndarray, w: np.ndarray,
              sigma: float) -> tuple[np.ndarray, float]:
    """P-spline both coordinates of (n, 2) samples; return the fit at ``tau`` and its edf."""
    b = basis.design(tau)
    fits = [robust_smooth(basis, tau, xy[:, j], w, sigma) for j in range(2)]
    return np.column_stack([b @ f.coef for f in fits]), fits[0].edf + fits[1].edf


def xy_noise(xy: np.ndarray) -> float:
    """Difference-based noise SD of the seen samples of an (n, 2) track (0 if unknown)."""
    values = [difference_noise_sd(xy[:, j][np.isfinite(xy[:, j])]) for j in range(2)]
    finite = [v for v in values if np.isfinite(v)]
    return float(np.sqrt(np.mean(np.square(finite)))) if finite else 0.0


def _smooth_angle(tau: np.ndarray, points: np.ndarray, w: np.ndarray, shape: np.ndarray, *,
                  sigma: float, basis: SplineBasis) -> SplineFit:
    """Smooth the per-frame Procrustes angles (weights: the rotational inertia)."""
    gamma, inertia = rp.frame_angles(points, w, shape)
    good = np.isfinite(gamma)
    gamma = np.where(good, np.unwrap(np.where(good, gamma, 0.0)), np.nan)
    return robust_smooth(basis, tau, gamma, inertia, sigma)


def fused_ankle(points: np.ndarray, w: np.ndarray, shape: np.ndarray, gamma: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """Per-frame ankle from every seen keypoint, pₖ − R(γ) dₖ, weighted mean, and its weight."""
    est = points - rp.rotate(shape, gamma)
    total = w.sum(axis=1)
    summed = (w[..., None] * np.nan_to_num(est)).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total[:, None] > 0, summed / total[:, None], np.nan), total


def rigid_residuals(points: np.ndarray, ankle_m: np.ndarray, gamma_rad: np.ndarray,
                    shape_m: np.ndarray) -> np.ndarray:
    """Keypoints minus the rigid foot's prediction, (n, K, 2)."""
    return points - ankle_m[:, None] - rp.rotate(shape_m, gamma_rad)


def robust_sigma(resid: np.ndarray, w: np.ndarray, dof: float) -> float:
    """Robust SD (MAD) of the seen residual coordinates, corrected for ``dof`` parameters."""
    r = resid[w > 0].ravel()
    if r.size <= dof + 1:
        return float("nan")
    mad = 1.4826 * float(np.median(np.abs(r)))
    return mad * float(np.sqrt(r.size / (r.size - dof)))


def _pass(tau: np.ndarray, points: np.ndarray, w: np.ndarray, fit: FreeFit, *, first: bool
          ) -> FreeFit:
    """One alternation: shape from the pose, then angle, then ankle."""
    shape_of = rp.median_shape if first else rp.mean_shape
    shape = shape_of(points, w, fit.ankle_m, fit.gamma_rad)
    angle = _smooth_angle(tau, points, w, shape, sigma=fit.sigma_m, basis=fit.basis)
    gamma = fit.basis.design(tau) @ angle.coef
    obs, obs_w = fused_ankle(points, w, shape, gamma)
    ankle, edf = smooth_xy(fit.basis, tau, obs, obs_w, fit.sigma_m)
    edf += angle.edf + 2 * (points.shape[1] - 1)
    return replace(fit, ankle_m=ankle, gamma_rad=gamma, shape_m=shape, gamma_fit=angle, edf=edf)


def _initial(tau: np.ndarray, points: np.ndarray, w: np.ndarray, names: tuple[str, ...],
             basis: SplineBasis) -> FreeFit:
    """Ankle and angle smoothed from the raw keypoints, before any shape is known."""
    ankle_raw = np.where(w[:, :1] > 0, points[:, 0], np.nan)
    sigma = xy_noise(ankle_raw)
    if np.count_nonzero(w[:, 0] > 0) < MIN_SEEN:  # no ankle: the foot points' centre
        ankle_raw = rp.mean_points(np.where(w[..., None] > 0, points, np.nan))
        sigma = xy_noise(ankle_raw)
    ankle, _ = smooth_xy(basis, tau, ankle_raw, np.isfinite(ankle_raw).all(axis=1).astype(float),
                         sigma)
    raw = rp.initial_angles(points, w, names)
    good = np.isfinite(raw)
    raw = np.where(good, np.unwrap(np.where(good, raw, 0.0)), np.nan)
    angle = robust_smooth(basis, tau, raw, good.astype(float), difference_noise_sd(raw[good]))
    return FreeFit(ankle_m=ankle, gamma_rad=basis.design(tau) @ angle.coef,
                   shape_m=np.zeros((len(names), 2)), sigma_m=sigma, weights=w, basis=basis,
                   gamma_fit=angle, edf=0.0)


def fit_free(tau: np.ndarray, points: np.ndarray, w: np.ndarray, names: tuple[str, ...], *,
             passes: int, huber_k: float, max_basis: int) -> FreeFit:
    """Fit the free rigid foot to one stance.

    Parameters
    ----------
    tau : ndarray, shape (n,)
        Normalised stance time.
    points, w : ndarray, shapes (n, K, 2) and (n, K)
        Keypoints (ankle first) in metres and prior weights (0 where missing).
    names : tuple of str
        The K keypoint names.
    passes : int
        Alternations of shape and pose.
    huber_k : float
        Huber threshold in noise SDs.
    max_basis : int
        Most B-spline basis functions.

    Returns
    -------
    FreeFit
    """
    fit = _initial(tau, points, w, names, spline_basis(len(tau), 2, max_basis))
    for i in range(passes):
        fit = _pass(tau, points, fit.weights, fit, first=i == 0)
        resid = rigid_residuals(points, fit.ankle_m, fit.gamma_rad, fit.shape_m)
        sigma = robust_sigma(resid, w, fit.edf)
        sigma = sigma if np.isfinite(sigma) else fit.sigma_m
        dist = np.linalg.norm(np.nan_to_num(resid), axis=-1) / np.sqrt(2.0)
        fit = replace(fit, sigma_m=sigma, weights=w * huber_weights(dist, sigma, huber_k))
    return fit
