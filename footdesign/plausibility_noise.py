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
from collections.abc import Callable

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
    floors = _floors_m(gamma_rad, keypoint_noise_m, keypoints, lambda rows: rows[:2])
    return floors[0], floors[1]


def measure_noise_floor_m(gamma_rad: FloatArray, keypoint_noise_m: float,
                          keypoints: int = FOOT_KEYPOINTS) -> tuple[float, float, float]:
    """Return the least 1-SD error of the foot's length, ankle height and roll-over radius.

    Under the module's quadratic model h = c0 + c1 u + c2 u², u = (γ − centre) / half over
    the samples' foot angles: the length's row is the toe's x_C row less the heel's (the x
    extent between the contacts at the extreme angles), the height's is h(0), and the
    roll-over radius, the mean of ρ = h + h″ over the angles (:func:`footdesign.rollover.
    rollover_radius_m`), has the row (1, 0, 1/3 + 2 / half²).

    Parameters
    ----------
    gamma_rad : (n,) array
        Every sample's foot angle, all stances pooled (rad).
    keypoint_noise_m : float
        The keypoints' noise SD per coordinate in the stances' metres (NaN: unknown).
    keypoints : int
        Foot keypoints per frame.

    Returns
    -------
    (float, float, float)
        SDs of the length, the ankle height and the roll-over radius (m); NaN as
        :func:`end_noise_floor_m`.
    """
    floors = _floors_m(gamma_rad, keypoint_noise_m, keypoints, lambda rows: rows[2:])
    return floors[0], floors[1], floors[2]


def _floors_m(gamma_rad: FloatArray, keypoint_noise_m: float, keypoints: int,
              pick: Callable[[list[FloatArray]], list[FloatArray]]) -> list[float]:
    """σ √(r Σ rᵀ) for the rows ``pick`` keeps of :func:`_rows` (m; NaN as documented)."""
    g = np.asarray(gamma_rad, dtype=float)
    if not math.isfinite(keypoint_noise_m) or np.unique(g).size < 4:
        return [math.nan] * 3
    centre, half = 0.5 * (g.max() + g.min()), 0.5 * float(np.ptp(g))
    u = (g - centre) / half
    design = np.column_stack([np.ones_like(u), u, u * u])
    cov = np.linalg.inv(design.T @ design)
    sigma = fused_noise_m(keypoint_noise_m, keypoints)
    return [sigma * math.sqrt(float(row @ cov @ row)) for row in pick(_rows(centre, half))]


def _rows(centre: float, half: float) -> list[FloatArray]:
    """d(measure) / d(c0, c1, c2): heel x_C, toe x_C, length, h(0), mean ρ.

    x_C = h sin γ + h′ cos γ (h′ = dh/du / half): sin γ (1, u, u²) + cos γ (0, 1, 2u) / half.
    """
    ends = []
    for end in (-1.0, 1.0):
        gamma = centre + half * end
        ends.append(np.array([math.sin(gamma), math.sin(gamma) * end + math.cos(gamma) / half,
                              math.sin(gamma) + 2.0 * end * math.cos(gamma) / half]))
    u0 = -centre / half
    return [ends[0], ends[1], ends[1] - ends[0], np.array([1.0, u0, u0 * u0]),
            np.array([1.0, 0.0, 1.0 / 3.0 + 2.0 / half**2])]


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
