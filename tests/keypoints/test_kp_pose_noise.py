"""The stance P-splines where the keypoint noise SD reads low (issue 9, real keypoints).

MediaPipe's foot keypoints err together (the whole foot jitters), which the rigid foot's
residuals across keypoints cannot see; C_p with that SD chose 9–12 effective parameters for
13–20 samples of the real clip and, across holes of dropped frames, swung metres off.
`keypoints.trajectory.rigid_spline.admissible` keeps the fit averaging and near its data.
"""

from __future__ import annotations

import numpy as np

from keypoints.trajectory.rigid_free import fit_free
from keypoints.trajectory.rigid_pose import rotate
from keypoints.trajectory.rigid_spline import robust_smooth, spline_basis

SHAPE_M = np.array([[0.0, 0.0], [-0.05, -0.07], [0.15, -0.08], [0.13, -0.075]])
NAMES = ("ankle", "heel", "big_toe", "small_toe")


def _stance(n: int = 16) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A rolling rigid foot: (tau, true ankle (n, 2), clean keypoints (n, 4, 2)), metres."""
    tau = np.linspace(0.0, 1.0, n)
    gamma = np.radians(-15.0 + 40.0 * tau**2)
    ankle = np.column_stack([0.12 * tau, 0.08 + 0.04 * tau**3])
    return tau, ankle, ankle[:, None] + rotate(SHAPE_M, gamma)


def test_common_jitter_is_not_interpolated() -> None:
    """A foot jittering as a whole (6 mm, plus 1.5 mm per keypoint), 16 samples, 10 seeds.

    The residuals across keypoints see only the 1.5 mm, and C_p with it fitted the 6 mm as
    motion: 15.7–23.8 effective parameters for the two ankle coordinates (≈ 12 each:
    interpolation), 5.4 mm RMS. Capped at half the samples a coordinate: ≤ 15.0, 4.24 mm.
    Bounds: 16 (the cap, 8 a coordinate) and 4.8 mm (half-way between before and after;
    10 seeds' mean, its SD ≈ 0.2 mm).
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
    assert max(edfs) <= 16.0 + 1e-6
    assert float(np.mean(rms)) <= 0.0048


def test_spline_stays_near_its_data_across_holes() -> None:
    """Holes of 4 and 2 samples and a down-weighted end, σ read 5× low (2 mm for 10 mm).

    Before: C_p chose interpolation (edf ≈ 12 of 12 samples seen) and the fit left the seen
    samples' range by up to 170 mm over 40 seeds; now by at most 10 mm, within 4 noise SDs
    (40 mm).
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
        fit = robust_smooth(basis, tau, y, w, sigma=0.002)
        curve = dense @ fit.coef
        seen = y[np.isfinite(y)]
        worst = max(worst, float(curve.max() - seen.max()), float(seen.min() - curve.min()))
        assert fit.edf <= 0.5 * 12 + 1e-6
    assert worst <= 4.0 * 0.01
