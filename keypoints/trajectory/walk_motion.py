"""How the walker and each footfall move: the walking speed, each footfall's hip travel.

What `keypoints.trajectory.heading.classify` reads to tell forward walking from standing,
turning and walking backward (`FootfallMotion`), and the walker's speed in the picture.
"""

from __future__ import annotations

import numpy as np

from keypoints.nanstats import nanmedian
from keypoints.trajectory.bearing import assigned
from keypoints.trajectory.footfalls import Footfall
from keypoints.trajectory.ground import GroundLine
from keypoints.trajectory.heading import FootfallMotion, facing_sign
from keypoints.trajectory.legs import LegPoints
from keypoints.trajectory.scale import Scale

_WALK_HALF_S = 0.25  # walking speed over ±0.25 s (about a step)


def walking_speed_px_s(pelvis_px: np.ndarray, rate_hz: float) -> float:
    """Return the walker's speed (px/s): the median of the pelvis's x travel over 0.5 s.

    Over about a step, so that neither the keypoint noise (which a frame-to-frame speed
    turns into a bias that grows with the frame rate) nor the speed's swing within the step
    counts; standing and turning samples lower the median as they should.
    """
    k = max(int(round(_WALK_HALF_S * rate_hz)), 1)
    x = pelvis_px[:, 0]
    if len(x) <= 2 * k:
        return float("nan")
    return float(nanmedian(np.abs(x[2 * k:] - x[:-2 * k]))) * rate_hz / (2 * k)


def footfall_motion(legs: dict[str, LegPoints], falls: list[Footfall], pelvis: np.ndarray, *,
            ground: GroundLine, scale: Scale, rate_hz: float) -> list[FootfallMotion]:
    """Facing, hip displacement (whole and by thirds) and duration of each footfall."""
    out = []
    names = legs["L"].contact_names
    for f in falls:
        feet = assigned(legs, f, "contacts")
        heel = feet[:, names.index("Heel"), 0] if "Heel" in names else np.full(len(feet), np.nan)
        toe = feet[:, names.index("BigToe"), 0] if "BigToe" in names else heel
        hip = ground.to_ground(pelvis[f.start:f.stop], None)[:, 0] / scale.px_per_m_by_leg[f.leg]
        edges = np.linspace(0, len(hip) - 1, 4).round().astype(int)
        thirds = [displacement(hip[a:b + 1]) for a, b in zip(edges[:-1], edges[1:], strict=True)]
        out.append(FootfallMotion(facing=facing_sign(heel, toe),
                                  hip_dx_m=np.nan_to_num(displacement(hip)),
                                  duration_s=max(f.stop - f.start - 1, 1) / rate_hz,
                                  hip_dx_thirds_m=(thirds[0], thirds[1], thirds[2])))
    return out


def displacement(x: np.ndarray) -> float:
    """Return the last seen minus the first seen value of x (NaN if seen fewer than twice)."""
    good = np.flatnonzero(np.isfinite(x))
    return float(x[good[-1]] - x[good[0]]) if good.size > 1 else float("nan")
