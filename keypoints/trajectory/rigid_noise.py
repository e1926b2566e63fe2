"""The noise a stance's pose trajectories carry in time: its SD and its correlation over frames.

A pose estimator's foot keypoints err in two ways that the rigid foot's residuals across the
keypoints of one frame (`rigid_pose.frame_residual_array`) cannot both see:

- a part common to the foot's keypoints (MediaPipe regresses them together: the whole foot
  jitters), which moves the fused ankle and foot angle as if it were motion, and so is absent
  from the residuals across keypoints. On the real clip `sports2d_demo4` the fused ankle's own
  third differences read 1.4–8× the keypoint SD those residuals give (1.9–13 mm), and C_p
  with the smaller SD chose 9–12 effective parameters for 13–20 samples: nearly interpolation;
- a correlation over frames (a detector's temporal filter): an AR(1) error of lag-1 correlation
  a has third differences of variance (20 − 30a + 12a² − 2a³) σ² instead of 20 σ² (0.43 σ at
  a = 0.72), so the differences alone read low. The per-frame rigid residuals, which hold no
  motion, measure a: their lag-1 correlation (`lag1_correlation`), assumed the same for the
  part common to the keypoints (a detector filters every landmark alike).

So the SD a pose series is smoothed with is the larger of the keypoint SD propagated to it and
its own weighted third differences corrected for a (`series_noise_sd`), and C_p counts the
correlation (`rigid_spline.cp_path`).
"""

from __future__ import annotations

from math import comb

import numpy as np

_MAD_TO_SD = 1.4826
MAX_AR1 = 0.9  # beyond, a stance of 10–20 frames holds fewer than two independent errors


def difference_variance_ratio(ar1: float, order: int = 3) -> float:
    """Var(Δᵏe) of a unit AR(1) error of lag-1 correlation ``ar1``, over the white C(2k, k).

    Σᵢⱼ cᵢ cⱼ a^|i−j| with c the k-th difference's binomial coefficients (1 for a = 0).
    """
    c = np.diff(np.eye(order + 1), n=order, axis=0)[0]
    lags = np.abs(np.subtract.outer(np.arange(order + 1), np.arange(order + 1)))
    return float(c @ (ar1**lags) @ c) / comb(2 * order, order)


def series_noise_sd(y: np.ndarray, w: np.ndarray, *, ar1: float = 0.0, order: int = 3
                    ) -> float:
    """Robust unit-weight noise SD of a weighted smooth series from its differences.

    The series' seen samples (w > 0, finite y; var(yᵢ) = σ² / wᵢ) are differenced ``order``
    times; each difference is divided by its white-noise SD √(Σ cⱼ² / wᵢ₊ⱼ), and the MAD of
    those is corrected for an AR(1) correlation ``ar1`` (`difference_variance_ratio`).

    Parameters
    ----------
    y : ndarray, shape (n,)
        Samples (any unit), NaN where missing.
    w : ndarray, shape (n,)
        Prior weights (inverse variances relative to σ²), 0 where missing.
    ar1 : float
        Lag-1 correlation of the noise per frame.
    order : int

    Returns
    -------
    float
        σ in the unit of ``y``; NaN with fewer than three differences.
    """
    good = np.isfinite(y) & np.isfinite(w) & (w > 0)
    yy, ww = np.asarray(y, dtype=float)[good], np.asarray(w, dtype=float)[good]
    if yy.size < order + 3:
        return float("nan")
    c = np.diff(np.eye(order + 1), n=order, axis=0)[0]
    diffs = np.convolve(yy, c[::-1], mode="valid")
    var = np.convolve(1.0 / ww, c[::-1] ** 2, mode="valid")
    z = diffs / np.sqrt(var)
    sd = _MAD_TO_SD * float(np.median(np.abs(z)))
    return sd / float(np.sqrt(difference_variance_ratio(ar1, order)))


def lag1_correlation(residuals: list[np.ndarray]) -> float:
    """Pooled lag-1 correlation over frames of per-frame rigid residuals, in [0, `MAX_AR1`].

    Parameters
    ----------
    residuals : list of ndarray, shape (n, K, 2)
        Each stance's `rigid_pose.frame_residual_array` (NaN where unseen); pairs of
        consecutive samples where both are seen enter Σ rₜ rₜ₊₁ / √(Σ rₜ² Σ rₜ₊₁²).

    Returns
    -------
    float
        0 without pairs (white noise assumed) or for a negative estimate.
    """
    num = den_a = den_b = 0.0
    for r in residuals:
        a, b = r[:-1].ravel(), r[1:].ravel()
        both = np.isfinite(a) & np.isfinite(b)
        num += float(np.sum(a[both] * b[both]))
        den_a += float(np.sum(a[both] ** 2))
        den_b += float(np.sum(b[both] ** 2))
    if den_a <= 0 or den_b <= 0:
        return 0.0
    return float(np.clip(num / np.sqrt(den_a * den_b), 0.0, MAX_AR1))
