"""The points a foot bears weight on, from which the ground line is fitted.

Before the footfalls are known, the contact keypoints moving slower than a fraction of the hip's
speed (`still_points`); once they are, each footfall's heel in its first fifth, its toes in its
last fifth and its ankle throughout (`bearing_points`), each on its depth side
(`keypoints.trajectory.ground.depth_side`: after a turn the near leg is the far one).
"""

from __future__ import annotations

import numpy as np

from keypoints.trajectory.footfalls import SIDES, Footfall
from keypoints.trajectory.ground import depth_side
from keypoints.trajectory.legs import LegPoints

_BEARING_FRACTION = 0.2


def point_speed(xy: np.ndarray, rate_hz: float) -> np.ndarray:
    """Return |d xy / dt| along axis 0 (central differences), same shape minus the last axis."""
    return np.asarray(np.linalg.norm(np.gradient(xy, axis=0), axis=-1) * rate_hz)


def still_points(legs: dict[str, LegPoints], hip_speed: float, rate_hz: float,
                  ratio: float, reverse: np.ndarray) -> dict[str, np.ndarray]:
    """Return the contact keypoints moving slower than ``ratio`` × the hip speed, per depth side.

    ``reverse`` (n,): the frames walked right → left (`depth_side`).
    """
    out: dict[str, list[np.ndarray]] = {leg: [] for leg in SIDES}
    for leg, pts in legs.items():
        with np.errstate(invalid="ignore"):
            still = point_speed(pts.contacts, rate_hz) < ratio * hip_speed
        for way, frames in ((1, ~reverse), (-1, reverse)):
            out[depth_side(leg, way)].append(pts.contacts_raw[still & frames[:, None]])
    return {leg: np.concatenate(v) for leg, v in out.items()}


def bearing_span(part: str, start: int, stop: int) -> slice:
    """Return the samples of a stance where a contact keypoint bears weight.

    The heel in the first fifth, the toes in the last fifth, the ankle (no foot points) always.
    """
    k = max(int(round(_BEARING_FRACTION * (stop - start))), 1)
    if part == "Heel":
        return slice(start, start + k)
    return slice(start, stop) if part == "Ankle" else slice(stop - k, stop)


def side_rows(fall: Footfall) -> np.ndarray:
    """Return the sample indices (stop − start,) of a footfall."""
    return np.arange(fall.start, fall.stop)


def assigned(legs: dict[str, LegPoints], fall: Footfall, name: str) -> np.ndarray:
    """Return a footfall's ``name`` points (hip, knee, ankle, contacts_raw…), side per sample."""
    stack = np.stack([getattr(legs[s], name) for s in SIDES])  # (2, n, ...)
    return np.asarray(stack[fall.side, side_rows(fall)])


def bearing_points(legs: dict[str, LegPoints], falls: list[Footfall], reverse: np.ndarray
                    ) -> dict[str, np.ndarray]:
    """Return the raw weight-bearing contact keypoints of every footfall, per depth side.

    The side of its majority leg in the way it walks (``reverse`` at its middle sample).
    """
    chunks: dict[str, list[np.ndarray]] = {leg: [] for leg in SIDES}
    names = legs["L"].contact_names
    for f in falls:
        raw = assigned(legs, f, "contacts_raw")
        side = depth_side(f.leg, -1 if reverse[(f.start + f.stop) // 2] else 1)
        for j, part in enumerate(names):
            chunks[side].append(raw[bearing_span(part, 0, f.stop - f.start), j])
    return {leg: np.concatenate(c) if c else np.zeros((0, 2)) for leg, c in chunks.items()}
