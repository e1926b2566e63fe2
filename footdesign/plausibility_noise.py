"""How well the keypoints' own noise lets any fit place the foot's ends (issue 9, item 7).

The trajectory stage fits one rolling foot to each leg's stances before the foot fit sees them
(`keypoints.trajectory.rigid_rolling`): the stance paths it hands over agree with one another
through that shared foot, so a bootstrap over them (:mod:`footdesign.plausibility_confidence`)
can state an end to a millimetre from keypoints 10 mm apart. What the raw keypoints allow is a
floor no smoothing lowers: the contact point's x at a foot angle γ is

    x_C(γ) = h(γ) sin γ + h′(γ) cos γ                                  (DESIGN §3, Eq. 12)

(a profile point (x, y) has h = x sin γ − y cos γ, h′ = x cos γ + y sin γ), so an end's x is
as uncertain as h and its slope at the first or last foot angle. :func:`end_noise_floor_m`
takes the least model that gives a heel and a toe of their own, h quadratic in γ, fitted by
least squares to the samples' foot angles with a height noise σ_kp / √(2 m): each frame's m
foot keypoints give at most 2 m coordinates of noise σ_kp about the one foot (m = 4,
BODY_25's ankle, heel, big and small toe). Every simplification makes it smaller than the truth
— a richer profile, fewer keypoints, the stances' offsets and the unknown foot angles only
widen it — so an end's uncertainty below it is not one the data give.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: Most foot keypoints one frame gives (BODY_25: ankle, heel, big toe, small toe).
FOOT_KEYPOINTS = 4


def end_noise_floor_m(gamma_rad: FloatArray, keypoint_noise_m: float,
                      keypoints: int = FOOT_KEYPOINTS) -> tuple[float, float]:
    """Return the least 1-SD error of the heel's and the toe's x the keypoints' noise allows.

    Parameters
    ----------
    gamma_rad : (n,) array
        Every sample's foot angle, all stances pooled (rad).
    keypoint_noise_m : float
        The keypoints' noise SD per coordinate, in the stances' metres (the trajectory
        stage's ``noise_sd_m``; NaN: unknown).
    keypoints : int
        Foot keypoints per frame (m above).

    Returns
    -------
    (float, float)
        SD of x_C at the smallest and at the largest foot angle (m) under the module's
        quadratic model; NaN when the noise is unknown or fewer than 4 distinct angles.
    """
    g = np.asarray(gamma_rad, dtype=float)
    if not math.isfinite(keypoint_noise_m) or np.unique(g).size < 4:
        return math.nan, math.nan
    centre, half = 0.5 * (g.max() + g.min()), 0.5 * float(np.ptp(g))
    u = (g - centre) / half
    design = np.column_stack([np.ones_like(u), u, u * u])
    cov = np.linalg.inv(design.T @ design)
    sigma = fused_noise_m(keypoint_noise_m, keypoints)
    out = []
    for end in (-1.0, 1.0):
        gamma = centre + half * end
        # d x_C / d(c0, c1, c2): sin γ (1, u, u²) + cos γ (0, 1, 2u) / half (h′ = dh/du / half)
        row = np.array([math.sin(gamma), math.sin(gamma) * end + math.cos(gamma) / half,
                        math.sin(gamma) + 2.0 * end * math.cos(gamma) / half])
        out.append(sigma * math.sqrt(float(row @ cov @ row)))
    return out[0], out[1]


def fused_noise_m(keypoint_noise_m: float, keypoints: int = FOOT_KEYPOINTS) -> float:
    """Return the least noise of one frame's ankle position the keypoints allow (m).

    σ_kp / √(2 m): the frame's m foot keypoints give at most 2 m coordinates about the one
    foot (NaN: the noise unknown).
    """
    return keypoint_noise_m / math.sqrt(2 * keypoints)


def stance_keypoint_noise_m(noise_sd_m: list[float]) -> float:
    """Return the keypoint noise of a set of stances: the median of their ``noise_sd_m`` (m).

    The median, as one stance's estimate may be inflated by a swap or a dropout it kept
    (NaN when none is finite).
    """
    finite = [v for v in noise_sd_m if math.isfinite(v) and v >= 0.0]
    return float(np.median(finite)) if finite else math.nan
