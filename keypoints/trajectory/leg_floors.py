"""How far apart the two legs' floors lie in their ground frames, from their fused ankles.

Both feet stand on one floor. Each leg's heights are measured from its own ground line (the
legs are at two depths, so a camera above the floor sees their floors at two image heights),
fitted through ~20 raw contact keypoints a leg: its offset is off by ±1–2 mm, and the small
toe, ~4 cm lateral of the leg, is seen off the leg's floor by perspective (±6 mm for a camera
0.9 m up and 6 m away: the near foot's below, the far foot's above). The legs' rolling lines
(`keypoints.trajectory.rigid_foot`) find each floor, but from the ankle's advance per radian
rolled, which scatters by ±3 mm a leg; their mean is kept as the sole.

The fused ankle height is a function of the foot angle, h(γ) above the floor, the same for
both feet (one foot shape, mirrored; the same assumption as one sole offset for both legs),
and fused from every foot keypoint of every stance (~1 mm noise). At the same foot angle the
two legs' fused ankles therefore differ by the step between their floors in their frames:
its median over the foot angles both legs rolled through is that step.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from keypoints.trajectory.rigid_foot import FusedStance

_BIN_RAD = 0.05  # foot-angle bins of the ankle-height curve: h changes < 5 mm across one
_MIN_OVERLAP_RAD = 0.3  # the legs' common foot-angle range needed (a stance rolls ~1 rad)
_MIN_PER_BIN = 3
_ROLLING = "rigid_rolling"
_FOOT_METHODS = (_ROLLING, "rigid_foot")


def ankle_curve(fused: Sequence[FusedStance | None]) -> tuple[np.ndarray, np.ndarray]:
    """Return a leg's ankle height against foot angle: bin centroids (γ, y), sorted by γ.

    Parameters
    ----------
    fused : sequence of FusedStance or None
        One leg's fused stances; only ``rigid_rolling`` ones count. Heights in the given
        ground frame (the rolling line's ``ground_m`` added back).

    Returns
    -------
    gamma_rad, y_m : ndarray, shape (B,)
        Mean foot angle and mean ankle height of each 0.05 rad bin with ≥ 3 samples.
    """
    rolled = [f for f in fused if f is not None and f.method == _ROLLING]
    if not rolled:
        return np.zeros(0), np.zeros(0)
    gamma = np.concatenate([f.foot_angle_rad for f in rolled])
    y = np.concatenate([f.ankle_xy_m[:, 1] + f.ground_m for f in rolled])
    good = np.isfinite(gamma) & np.isfinite(y)
    gamma, y = gamma[good], y[good]
    index = np.floor(gamma / _BIN_RAD).astype(int)
    bins = [b for b in np.unique(index) if np.count_nonzero(index == b) >= _MIN_PER_BIN]
    g = np.array([gamma[index == b].mean() for b in bins])
    h = np.array([y[index == b].mean() for b in bins])
    return g, h


def leg_floor_step_m(left: Sequence[FusedStance | None], right: Sequence[FusedStance | None]
                     ) -> float | None:
    """Return floor_L − floor_R (m), each in its leg's ground frame; None if not measurable.

    The median, over the left leg's ankle-curve bins within the foot angles both legs rolled
    through, of the left curve minus the right one interpolated there (`ankle_curve`).

    Parameters
    ----------
    left, right : sequence of FusedStance or None
        Each leg's fused stances.

    Returns
    -------
    float or None
        None when either leg has no rolling stance or their common range of foot angles is
        under 0.3 rad.
    """
    gl, yl = ankle_curve(left)
    gr, yr = ankle_curve(right)
    if gl.size < 2 or gr.size < 2:
        return None
    lo, hi = max(gl[0], gr[0]), min(gl[-1], gr[-1])
    inside = (gl >= lo) & (gl <= hi)
    if hi - lo < _MIN_OVERLAP_RAD or not inside.any():
        return None
    return float(np.median(yl[inside] - np.interp(gl[inside], gr, yr)))


def leg_floors_m(sole: float, by_leg: dict[str, list[FusedStance | None]]
                  ) -> dict[str, float] | None:
    """Return each leg's floor (m, in its ground frame), or None to keep the shared sole.

    Their mean is the sole, their difference the step between the legs' floors that their
    fused ankles show at equal foot angles (`leg_floor_step_m`): each leg's
    ground line, through ~20 raw contact keypoints, is off by ±1–2 mm, and its own rolling
    line by ±3 mm. None unless both legs rolled through a common range of foot angles.
    """
    step = leg_floor_step_m(by_leg["L"], by_leg["R"])
    if step is None or not np.isfinite(sole):
        return None
    return {"L": sole + step / 2, "R": sole - step / 2}


def rolling_line_m(fused: Sequence[FusedStance | None]) -> float:
    """Return the median height (m) of the line a leg's foot rolls on (NaN if it never rolls).

    `fuse_stances` finds it from the rolling kinematics (the contact is the instantaneous
    centre of rotation): below the ground line through the keypoints, which sit above the sole.
    """
    found = [f.ground_m for f in fused if f is not None and f.method == _ROLLING]
    return float(np.median(found)) if found else float("nan")


def rolling_confirmed(by_leg: dict[str, list[FusedStance | None]], *, tolerance_m: float,
                      lone_m: float) -> bool:
    """Whether the legs' rolling lines confirm each other (else no leg's is to be kept).

    Both feet are one foot shape on one floor: each leg's rolling line lies below its own
    ground line by the same sole depth, up to ±3 mm a leg for the rolling lines, ±1–2 mm for
    the ground lines and ±6 mm of perspective (module docstring). Two lines farther apart
    than ``tolerance_m`` say the rolling kinematics (the ankle's advance per radian rolled)
    do not hold on this walk: a real clip's foot angles, off by a few degrees at a stance's
    ends, move a line by centimetres, and which side of the per-leg gate it falls on then
    turns on a frame more or less at the events (a claimed frame rate, dropped files). When
    one leg's rolling foot was rejected, the other's line has no check but the prior and must
    lie within ``lone_m`` of its ground line. A leg without foot points, or only one leg with
    them, neither confirms nor contradicts.

    Parameters
    ----------
    by_leg : dict of str to list of FusedStance or None
        Each leg's (depth side's) fused stances.
    tolerance_m : float
        Largest difference between two legs' rolling lines (m).
    lone_m : float
        Largest distance of a rolling line from its ground line (m) when another leg with
        foot points did not roll.

    Returns
    -------
    bool
        True when fewer than two legs have foot points, when none of them rolled, or when
        the lines pass the checks above.
    """
    feet = [v for v in by_leg.values()
            if any(f is not None and f.method in _FOOT_METHODS for f in v)]
    lines = np.array([rolling_line_m(v) for v in feet])
    rolled = lines[np.isfinite(lines)]
    if lines.size < 2 or not rolled.size:
        return True
    if rolled.size < lines.size:
        return bool(np.all(np.abs(rolled) <= lone_m))
    return bool(np.ptp(lines) <= tolerance_m)
