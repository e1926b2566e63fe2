"""The stance P-splines on noise the keypoint residuals cannot see (issue 9, real keypoints).

MediaPipe's foot keypoints err together (the whole foot jitters) and their errors persist over
frames; on the real clip the smoothing chose 9–12 effective parameters for 13–20 samples and,
across holes of dropped frames, swung metres off (`keypoints.trajectory.rigid_noise`).
"""

from __future__ import annotations

import numpy as np
import pytest

from keypoints.trajectory.rigid_free import fit_free
from keypoints.trajectory.rigid_noise import (
    difference_variance_ratio,
    lag1_correlation,
    series_noise_sd,
)
from keypoints.trajectory.rigid_pose import frame_residual_array, rotate
from keypoints.trajectory.rigid_spline import robust_smooth, spline_basis

SHAPE_M = np.array([[0.0, 0.0], [-0.05, -0.07], [0.15, -0.08], [0.13, -0.075]])
NAMES = ("ankle", "heel", "big_toe", "small_toe")


def _ar1(rng: np.random.Generator, shape: tuple[int, ...], a: float) -> np.ndarray:
    """Unit-variance AR(1) noise along axis 0."""
    e = rng.normal(0.0, 1.0, shape)
    out = np.empty(shape)
    out[0] = e[0]
    for t in range(1, shape[0]):
        out[t] = a * out[t - 1] + np.sqrt(1.0 - a * a) * e[t]
    return out


def _stance(n: int = 16) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A rolling rigid foot: (tau, true ankle (n, 2), clean keypoints (n, 4, 2)), metres."""
    tau = np.linspace(0.0, 1.0, n)
    gamma = np.radians(-15.0 + 40.0 * tau**2)
    ankle = np.column_stack([0.12 * tau, 0.08 + 0.04 * tau**3])
    return tau, ankle, ankle[:, None] + rotate(SHAPE_M, gamma)


def test_common_jitter_is_not_fitted_as_motion() -> None:
    """A foot jittering as a whole (6 mm, plus 1.5 mm per keypoint): the ankle averages.

    The residuals across keypoints see only the 1.5 mm; with it C_p fitted the 6 mm as motion
    (16–24 effective parameters for the two ankle coordinates of 16 samples, 5.4 mm RMS over
    10 seeds). The ankle's own third differences see the 6 mm: ≤ 8.3 parameters, 3.8 mm.
    Bounds: 12 parameters (16 samples: 6 a coordinate keeps every one on two samples'
    worth of data or more) and 4.5 mm (the 6 mm common SD averaged over ≥ 2 samples, with
    the curve's bias).
    """
    edfs, rms = [], []
    for seed in range(10):
        rng = np.random.default_rng(seed)
        tau, ankle, clean = _stance()
        points = clean + rng.normal(0.0, 0.006, (16, 1, 2)) + rng.normal(0.0, 0.0015, (16, 4, 2))
        fit = fit_free(tau, points, np.ones((16, 4)), NAMES, passes=3, huber_k=1.345,
                       max_basis=12)
        edfs.append(fit.edf - fit.gamma_fit.edf - 2 * 3)
        rms.append(float(np.sqrt(np.mean((fit.ankle_m - ankle) ** 2))))
    assert max(edfs) <= 12.0
    assert float(np.mean(rms)) <= 0.0045


def test_spline_stays_near_its_data_across_holes() -> None:
    """Holes of 4 and 2 samples and a down-weighted end, σ read 5× low (2 mm for 10 mm).

    Before: C_p chose interpolation (edf ≈ 12 of 12 samples seen) and the fit left the seen
    samples' range by up to 170 mm over 40 seeds; now within 4 noise SDs (40 mm).
    """
    tau = np.linspace(0.0, 1.0, 18)
    basis = spline_basis(18, 2, 12)
    dense = basis.design(np.linspace(0.0, 1.0, 200))
    worst = 0.0
    for seed in range(40):
        rng = np.random.default_rng(seed)
        y = 0.1 * tau + 0.02 * np.sin(3.0 * tau) + rng.normal(0.0, 0.01, 18)
        y[[5, 6, 7, 8, 12, 13]] = np.nan
        w = np.ones(18)
        w[-1] = 0.05
        curve = dense @ robust_smooth(basis, tau, y, w, sigma=0.002).coef
        seen = y[np.isfinite(y)]
        worst = max(worst, float(curve.max() - seen.max()), float(seen.min() - curve.min()))
    assert worst <= 4.0 * 0.01


def test_lag1_correlation_of_frame_residuals() -> None:
    """AR(1) keypoint noise (a = 0.72, 0.1 s at 30 fps): the per-frame rigid residuals hold
    no motion, so their pooled lag-1 correlation is a; white noise gives 0 (clipped).

    Tolerance 0.06: 8 stances × 16 frames × 8 coordinates, ~5 of them free a frame (SE ≈
    √((1 − a²) / 600) ≈ 0.03, doubled for the frame fit's projection).
    """
    rng = np.random.default_rng(3)
    for a, expected in ((0.72, 0.72), (0.0, 0.0)):
        parts = []
        for _ in range(8):
            _, _, clean = _stance()
            noisy = clean + 0.004 * _ar1(rng, (16, 4, 2), a)
            parts.append(frame_residual_array(noisy, np.ones((16, 4), dtype=bool), SHAPE_M))
        assert lag1_correlation(parts) == pytest.approx(expected, abs=0.06)


def test_series_noise_sd_corrects_for_correlation() -> None:
    """Third differences of AR(1) noise read √(1.485 / 20) = 0.27 σ at a = 0.72; corrected,
    σ within 8 % (MAD on 4,000 differences: SE ≈ 1.17 / √4000 ≈ 2 %, the differences'
    own correlation × 2; and a smooth trend adds nothing measurable)."""
    rng = np.random.default_rng(4)
    t = np.linspace(0.0, 1.0, 4000)
    y = 0.1 * t**2 + 0.005 * _ar1(rng, (4000,), 0.72)
    w = np.ones(4000)
    assert difference_variance_ratio(0.72) == pytest.approx(
        (20 - 30 * 0.72 + 12 * 0.72**2 - 2 * 0.72**3) / 20)
    assert series_noise_sd(y, w, ar1=0.0) == pytest.approx(
        0.005 * np.sqrt(difference_variance_ratio(0.72)), rel=0.08)
    assert series_noise_sd(y, w, ar1=0.72) == pytest.approx(0.005, rel=0.08)
