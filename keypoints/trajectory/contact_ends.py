"""A stance's end samples taken with the foot already (or still) in the air, found and cut.

The footfall's events lie within a frame of the true ones, so at a low frame rate the sample
at heel strike may be taken before the heel lands, and the one at toe-off after the toe has
left (25 fps: up to 24 ms outside the contact, 10 of 106 samples on ``fps_25`` seed 2). Such a
sample lifts the ankle above its rolling path where the path's end slope places the foot's
ends: the fitted feet run long (docs/ARCHITECTURE.md, §footdesign.fit). A foot on the floor has
its lowest contact keypoint on the footfall's floor (y = 0) up to the keypoints' noise; one in
the air has it above. An end sample is off contact when that point stands above the floor by
more than ``sigmas`` noise SDs of the stance's lowest point (`smooth_noise_sd`, white noise on
a smooth series) and by more than ``floor_m``, while its inner neighbour is not (the foot
lands, or lifts, between the two). Only the first and the last sample are tested
(the events are within one frame of the truth), and only those shown off are cut: the ends
carry the most foot angle, and cutting every stance's end samples made the heights 30–100 %
worse.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np

from keypoints.errors import ParameterError
from keypoints.trajectory.footfalls import Footfall
from keypoints.trajectory.planted import lowest_height_m, smooth_noise_sd

MIN_LEFT = 5
"""Samples a stance keeps at least: the smooth_noise_sd needs five."""


@dataclass(frozen=True, kw_only=True)
class ContactEndParams:
    """When a stance's first or last sample is off contact.

    Attributes
    ----------
    sigmas : float
        Noise SDs of the stance's lowest contact keypoint above the floor beyond which an end
        sample is in the air. 3: a one-sided 0.13 % false alarm per end sample for Gaussian
        noise (the in-contact end samples of ``fps_25``, ``noise_2`` and ``noise_3`` × seeds
        0–3 reach at most 2.0 SDs, the ones 23–27 ms out of contact at 25 fps 2.9–6.5).
    floor_m : float
        ... and beyond this height: on noise-free keypoints the SD is ~0, and the heel and toe
        keypoints sit above the sole by a few millimetres each, not alike.
    """

    sigmas: float = 3.0
    floor_m: float = 0.005

    def __post_init__(self) -> None:
        if not (self.sigmas > 0 and self.floor_m >= 0):
            raise ParameterError(f"ContactEndParams: sigmas must be > 0 and floor_m >= 0, got "
                                 f"{self.sigmas}, {self.floor_m}")


def off_contact_ends(points_m: Mapping[str, np.ndarray], params: ContactEndParams
                     ) -> tuple[int, int]:
    """Return how many samples (0 or 1) to cut at the start and at the end of one stance.

    Parameters
    ----------
    points_m : mapping of str to ndarray, shape (m, 2)
        Ground-frame keypoints of one stance (x forward, y up from its footfall's floor, m),
        NaN where missing; the contact keys (``heel``, ``big_toe``, ``small_toe``) used, the
        ankle without a heel.
    params : ContactEndParams

    Returns
    -------
    (int, int)
        Samples to cut at the heel-strike and the toe-off end; (0, 0) without foot keypoints,
        or when fewer than ``5`` samples would be left.
    """
    if not any(k in points_m for k in ("heel", "big_toe", "small_toe")):
        return 0, 0
    m = len(next(iter(points_m.values())))
    low = lowest_height_m(points_m, m)
    sd = smooth_noise_sd(low)
    if not np.isfinite(sd):
        return 0, 0
    limit = max(params.sigmas * sd, params.floor_m)
    first, last = (_landing(low[end], low[inner], limit) for end, inner in ((0, 1), (-1, -2)))
    if m - first - last < MIN_LEFT:
        return 0, 0
    return first, last


def _landing(end_m: float, inner_m: float, limit_m: float) -> int:
    """Return 1 if the end sample is above the limit and its inner neighbour is not, else 0.

    A foot in the air at the end sample lands (or has lifted) before the next: that one is on
    the floor. Both above it say the floor there, or the keypoints' correlated error, is off
    (MediaPipe on sports2d_demo4: 13–20 mm over several samples, its second differences
    showing 2–6 mm), not the contact.
    """
    return int(bool(np.isfinite(end_m) and end_m > limit_m and np.isfinite(inner_m)
                    and inner_m <= limit_m))


def cut_ends(values: np.ndarray, first: int, last: int) -> np.ndarray:
    """Return ``values`` (m, ...) less ``first`` samples at the start and ``last`` at the end."""
    return values[first:len(values) - last]


def cut_stance(points: dict[str, np.ndarray], confidence: dict[str, np.ndarray], fall: Footfall,
         cut: tuple[int, int]
         ) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray], Footfall]:
    """Cut ``cut`` = (first, last) end samples, shown off contact, off a stance's arrays.

    The footfall's heel strike and toe-off move inward with them (`contact_ends`).
    """
    first, last = cut
    if not (first or last):
        return points, confidence, fall
    fall = replace(fall, start=fall.start + first, stop=fall.stop - last,
                   side=cut_ends(fall.side, first, last))
    return ({k: cut_ends(v, first, last) for k, v in points.items()},
            {k: cut_ends(v, first, last) for k, v in confidence.items()}, fall)
