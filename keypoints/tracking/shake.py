"""Camera shake: a per-frame image offset shared by every keypoint, found and taken out.

A camera on a hand or a soft floor moves the whole picture: every keypoint of the frame moves by
the same offset. A pose estimator's own errors are (nearly) independent between keypoints. So
the offset shows as the *common* part of the keypoints' fast residuals: each coordinate's
departure from a local quadratic over ``window_s`` (0.2 s: a walker's body moves smoothly at
that scale, the step's 2 Hz bob passes at > 97 %), and its median over the keypoints in each
frame. Without shake that median's variance is what independent errors give,
π/2 · (mean residual variance) / K; shake raises it. When the ratio exceeds ``min_ratio``
on either image axis the median is subtracted from every keypoint of the frame.

What this cannot do: the offset's slow part (below ~5 Hz; a drift) is indistinguishable from
the walker's own motion, and stays.
"""

from __future__ import annotations

import warnings

import numpy as np

from keypoints.tracking.filtering import lowpass

_MIN_POINTS = 5  # keypoints seen in a frame for its offset to be estimated


def fast_residuals_px(xy_px: np.ndarray, rate_hz: float, window_s: float) -> np.ndarray:
    """Each coordinate's departure (n, K, 2) from a local quadratic over ``window_s``.

    NaN where the keypoint is missing or its run is shorter than the window.
    """
    n, k, _ = xy_px.shape
    flat = xy_px.reshape(n, 2 * k)
    window = max(int(round(window_s * rate_hz)) // 2 * 2 + 1, 5)
    smooth = lowpass(flat, rate_hz, method="savgol", window_s=window / rate_hz, polyorder=2)
    residual = flat - smooth
    residual[residual == 0.0] = np.nan  # runs too short to smooth are left as they are
    return residual.reshape(n, k, 2)


def common_offsets_px(residual_px: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per frame, the median residual over the keypoints (n, 2), and its variance ratio (2,).

    The ratio is the offsets' variance over what independent keypoint errors would give
    (π/2 · residual variance / K per frame), both robust (1.4826 · median |·|, so the few
    frames where the whole body jerks, a heel strike, do not count); ≈ 1 without shake. NaN
    offsets where fewer than 5 keypoints are seen.
    """
    seen = np.isfinite(residual_px).sum(axis=1)  # (n, 2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # frames with no keypoint
        offsets = np.nanmedian(residual_px, axis=1)
        offsets[seen < _MIN_POINTS] = np.nan
        ok = np.isfinite(offsets)
        ratio = np.full(2, np.nan)
        for axis in (0, 1):
            rows = ok[:, axis]
            if rows.sum() < 10:
                continue
            pooled = _robust_sd(residual_px[rows, :, axis])
            expected = np.pi / 2 * pooled**2 * np.mean(1.0 / seen[rows, axis])
            if expected > 0:
                ratio[axis] = _robust_sd(offsets[rows, axis]) ** 2 / expected
    return offsets, ratio


def _robust_sd(values: np.ndarray) -> float:
    """1.4826 × the median absolute value of the finite values (their median is ~0)."""
    return float(1.4826 * np.nanmedian(np.abs(values)))


def remove_shake(xy_px: np.ndarray, rate_hz: float, *, window_s: float = 0.2,
                 min_ratio: float = 4.0) -> tuple[np.ndarray, float]:
    """Take a detected camera shake out of the walker's keypoints.

    Parameters
    ----------
    xy_px : ndarray, shape (n, K, 2)
        Keypoints on a regular grid (px), NaN where missing.
    rate_hz : float
        Sampling rate of the grid.
    window_s : float
        Length of the local quadratic whose residuals are the fast part.
    min_ratio : float
        Variance ratio (`common_offsets_px`) above which the common part is camera shake
        (4: its SD twice what independent errors give; the ratio's sampling error over
        ≥ 100 frames is ~15 %).

    Returns
    -------
    xy_px : ndarray, shape (n, K, 2)
        With the per-frame offsets subtracted (unchanged when no shake is found).
    shake_px : float
        RMS of the removed offsets over both axes (px); 0.0 when no shake is found.
    """
    offsets, ratio = common_offsets_px(fast_residuals_px(xy_px, rate_hz, window_s))
    if not np.nanmax(np.nan_to_num(ratio, nan=0.0)) > min_ratio:
        return xy_px, 0.0
    offsets = np.nan_to_num(offsets, nan=0.0)
    return xy_px - offsets[:, None, :], float(np.sqrt(np.mean(offsets**2)))
