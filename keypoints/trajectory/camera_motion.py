"""A moving camera, told from the planted feet: they must not slide backward in the picture.

On a fixed camera a planted foot's keypoints move forward only, slowly: the foot rolls without
slip about its contact, so a point above the contact moves at ẋ = ω (y_P − y_C) ≥ 0 (DESIGN
§3), ~0.01–0.02 m/s at mid-stance for keypoints 10–25 mm above the sole. A camera panning to
follow the walker (handheld, or a tracking shot) moves the whole picture against the walk: a
planted foot then slides backward at the pan's speed, and no rolling foot explains its ankle
path (a foot fitted to it came out 19–22 mm RMS off in height at 30–50 % of the walking speed
followed, and one run called it plausible). The pipeline needs a fixed camera; a moving one is
said, not fitted. Feet that slide on a fixed camera (bad keypoints, a slippery floor) look the
same and are refused the same way.

The drift: per forward footfall, over its middle third (flat foot), each contact keypoint's
Theil–Sen slope of x against time, the median over the keypoints; the median over the
footfalls, in the walking direction (m/s). Only the samples read count: a sample interpolated
across absent frames lies on the chord of its two neighbours, and every pair it makes with
them has that one slope, which then outweighs the others in the median (the real clip with a
quarter of its frames removed, seed 5, its stances kept: −0.18 m/s with them, a moving camera
said; +0.07 without; +0.44 on all its frames).
"""

from __future__ import annotations

import numpy as np

from keypoints.errors import CameraMotionError
from keypoints.nanstats import nanmedian
from keypoints.trajectory.footfalls import SIDES, Footfall
from keypoints.trajectory.ground import GroundLine
from keypoints.trajectory.legs import LegPoints

#: A planted foot sliding back faster than this fraction of the walk's speed: the camera moves.
MAX_BACKWARD_RATIO = 0.1


def _slope(t_s: np.ndarray, x: np.ndarray) -> float:
    """Theil–Sen slope of x(t) over the finite samples (NaN below 3)."""
    good = np.isfinite(x)
    t, v = t_s[good], x[good]
    if len(t) < 3:
        return float("nan")
    i, j = np.triu_indices(len(t), 1)
    return float(np.median((v[j] - v[i]) / (t[j] - t[i])))


def _observed(leg: LegPoints, t: int) -> np.ndarray:
    """Return the leg's contacts (P, 2) at sample ``t``, NaN where none was read (filled)."""
    return np.where(np.isfinite(leg.contacts_raw[t]), leg.contacts[t], np.nan)


def planted_drift_m_s(legs: dict[str, LegPoints], used: list[tuple[Footfall, int]],
                      ground: GroundLine, px_per_m: float, rate_hz: float) -> float:
    """Return the planted feet's mid-stance x speed (m/s, + forward; NaN: none measured).

    Parameters
    ----------
    legs : dict of str to LegPoints
        Both labels' points, image-up px.
    used : list of (Footfall, int)
        The forward footfalls and their image directions (+1 left → right).
    ground : GroundLine
    px_per_m : float
    rate_hz : float
    """
    drifts = []
    for fall, direction in used:
        n = fall.stop - fall.start
        a, b = fall.start + n // 3, fall.start + n - n // 3
        side = fall.side[a - fall.start:b - fall.start]
        points = np.stack([_observed(legs[SIDES[s]], t) for s, t in zip(side, range(a, b),
                                                                         strict=True)])
        x = ground.to_ground(points, fall.leg)[..., 0] / px_per_m * direction  # (m, P)
        t = np.arange(a, b) / rate_hz
        drifts.append(nanmedian(np.array([_slope(t, x[:, k]) for k in range(x.shape[1])])))
    return float(nanmedian(np.array(drifts))) if drifts else float("nan")


def check_fixed_camera(drift_m_s: float, walk_m_s: float) -> None:
    """Raise `CameraMotionError` when the planted feet slide backward (a moving camera).

    Backward faster than `MAX_BACKWARD_RATIO` × the walker's speed in the picture: a fixed
    camera's planted keypoints move forward only (see top); 10 % of a 1.15 m/s walk is 5 SE
    of the drift at 3 px of noise (6 samples a footfall, 3 keypoints, ~7 footfalls).
    """
    if np.isfinite(drift_m_s) and np.isfinite(walk_m_s) and \
            drift_m_s < -MAX_BACKWARD_RATIO * walk_m_s:
        raise CameraMotionError(
            f"the camera moves, or the feet slide: the planted feet slide backward at "
            f"{-drift_m_s:.2f} m/s ({-drift_m_s / walk_m_s:.0%} of the walker's speed in the "
            f"picture), which no foot rolling on a floor does; a camera panning or travelling "
            f"to follow the walker is not supported: film with a fixed camera")
