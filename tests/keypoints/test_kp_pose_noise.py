"""The stance P-splines where the keypoint noise SD reads low (issue 9, real keypoints).

MediaPipe's foot keypoints err together (the whole foot jitters), which the rigid foot's
residuals across keypoints cannot see; C_p with that SD chose 9–12 effective parameters for
13–20 samples of the real clip and, across holes of dropped frames, swung metres off.
`keypoints.trajectory.rigid_spline.admissible` keeps the fit near its data.
"""

from __future__ import annotations

import numpy as np

from keypoints.trajectory.rigid_spline import robust_smooth, spline_basis


def test_spline_stays_near_its_data_across_holes() -> None:
    """Holes of 4 and 2 samples and a down-weighted end, σ read 5× low (2 mm for 10 mm).

    Before: C_p chose interpolation (edf ≈ 12 for 12 samples seen) and the fit left the seen
    samples' range by up to 170 mm over 40 seeds. Now it leaves it by no more than their
    largest step from one seen sample to the next plus 4 noise SDs (40 mm): a curve through
    its samples does not leave their range by more than its steps.
    """
    tau = np.linspace(0.0, 1.0, 18)
    basis = spline_basis(18, 2, 12)
    dense = basis.design(np.linspace(0.0, 1.0, 200))
    worst = -np.inf
    for seed in range(40):
        rng = np.random.default_rng(seed)
        y = 0.1 * tau + 0.02 * np.sin(3.0 * tau) + rng.normal(0.0, 0.01, 18)
        y[[5, 6, 7, 8, 12, 13]] = np.nan
        w = np.ones(18)
        w[-1] = 0.05
        curve = dense @ robust_smooth(basis, tau, y, w, sigma=0.002).coef
        seen = y[np.isfinite(y)]
        out = max(float(curve.max() - seen.max()), float(seen.min() - curve.min()))
        worst = max(worst, out - float(np.max(np.abs(np.diff(seen)))))
    assert worst <= 4.0 * 0.01
