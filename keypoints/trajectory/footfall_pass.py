"""Both feet's footfalls in the ground frame, at this clip's speed noise (stage ``trajectory``).

`foot_state` puts both labelled feet's contact points and ankles in metres in the ground frame
of each frame's depth side (`sided_ground`); `clip_footfalls` finds the footfalls with contact
speeds from the clip's own noise and the walker's speed (`contact_speed_m_s`). Both passes of
`keypoints.trajectory.extract` (labels repaired, then ground and scale refitted) use them.
"""

from __future__ import annotations

import numpy as np

from keypoints.params import TrajectoryParams
from keypoints.trajectory.events import (
    ground_speed_noise_m_s,
    running_median,
    white_speed_noise_m_s,
)
from keypoints.trajectory.foot_state import median_half_width, one_foot
from keypoints.trajectory.footfalls import SAME_FOOT_M, SIDES, Footfall, FootState, find_footfalls
from keypoints.trajectory.ground import GroundLine, depth_side
from keypoints.trajectory.legs import LegPoints
from keypoints.trajectory.planted import heelless_ankle_contact
from keypoints.trajectory.scale import Scale


def sided_ground(ground: GroundLine, xy: np.ndarray, leg: str, reverse: np.ndarray
                 ) -> np.ndarray:
    """Return a leg's image-up px (n, …, 2) in the ground frame of its depth side per frame."""
    there = ground.to_ground(xy, depth_side(leg, 1))
    back = ground.to_ground(xy, depth_side(leg, -1))
    return np.where(reverse.reshape((-1,) + (1,) * (xy.ndim - 1)), back, there)


def foot_state(legs: dict[str, LegPoints], ground: GroundLine, scale: Scale, rate_hz: float,
               reverse: np.ndarray, *, contact_height_m: float) -> FootState:
    """Both labelled feet's contact points and ankle x in metres (3-sample median).

    Without a heel point (toes only) the ankle is a contact too, at its own floor
    (`keypoints.trajectory.planted.heelless_ankle_contact`): the toes come down ~0.2 s after
    the heel.
    """
    contacts, ankles = [], []
    for leg in SIDES:
        s = scale.px_per_m_by_leg[leg]
        contacts.append(sided_ground(ground, legs[leg].contacts, leg, reverse) / s)
        ankles.append(sided_ground(ground, legs[leg].ankle, leg, reverse) / s)
    points = np.stack(contacts, axis=1)  # (n, 2, P, 2)
    ankle = np.stack(ankles, axis=1)  # (n, 2, 2)
    if legs["L"].has_feet and "Heel" not in legs["L"].contact_names:
        points = np.concatenate([points, heelless_ankle_contact(points, ankle, contact_height_m)],
                                axis=2)
    half = median_half_width(rate_hz)
    same = one_foot(np.stack([legs[leg].contacts_raw for leg in SIDES], axis=1),
                    np.stack([legs[leg].ankle for leg in SIDES], axis=1),
                    SAME_FOOT_M * scale.px_per_m)
    return FootState(contact_xy_m=running_median(points, half),
                     ankle_x_m=running_median(ankle[..., 0], half), rate_hz=rate_hz,
                     one_foot=same)


def clip_footfalls(legs: dict[str, LegPoints], ground: GroundLine, scale: Scale,
                   rate_hz: float, params: TrajectoryParams, *, walk_px_s: float,
                   reverse: np.ndarray) -> list[Footfall]:
    """Return every footfall of both feet (see `find_footfalls`).

    Footfalls are found with the speed a planted foot's points show in this clip (real
    keypoints wander: `ground_speed_noise_m_s`), their events placed with the speed white
    noise allows (`white_speed_noise_m_s`), each ``contact_speed_sigmas`` standard deviations
    and at least ``contact_speed_m_s``, or ``contact_speed_fraction`` × the walker's speed
    when that is lower (a slow walk).
    """
    state = foot_state(legs, ground, scale, rate_hz, reverse,
                       contact_height_m=params.contact_height_m)
    k = params.contact_speed_sigmas
    strict = max(contact_speed_m_s(params, walk_px_s / scale.px_per_m),
                 k * white_speed_noise_m_s(state))
    loose = max(strict, k * ground_speed_noise_m_s(state, params.contact_height_m))
    return find_footfalls(state, contact_height_m=params.contact_height_m,
                          bridge_height_m=params.bridge_height_m, contact_speed_m_s=loose,
                          min_stance_s=params.min_stance_s, strict_speed_m_s=strict,
                          report_short=True)


def contact_speed_m_s(params: TrajectoryParams, walk_m_s: float) -> float:
    """Return the contact speed: ``contact_speed_m_s``, at most the fraction of the walk's."""
    if params.contact_speed_fraction is None or not np.isfinite(walk_m_s) or walk_m_s <= 0:
        return params.contact_speed_m_s
    return min(params.contact_speed_m_s, params.contact_speed_fraction * walk_m_s)
