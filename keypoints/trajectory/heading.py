"""Which footfalls are forward walking: facing, travel, pace and stride (issue 9, item 8).

A real clip may hold standing, turning and walking backward. Hip motion alone misleads (walking
backward moves the hip the other way while the body still faces the same side), so a footfall
is *forward* when the foot points the way the hip travels (toes ahead of the heel along the
travel), the hip moves at least ``min_walk_speed_legs`` leg lengths per second over the whole
footfall and over each of its thirds (a footfall that ends in a stop or a turn, its hip
standing for its last third, is not a walking stance: the generator's ``turning``), and the same
foot's neighbouring footfalls, where seen, lie at least ``min_stride_legs`` leg lengths away on
the right sides (a shuffle before stopping is not a step). Without foot keypoints the facing
is taken to be the travel.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from keypoints.trajectory.footfalls import Footfall

FORWARD = "forward"


@dataclass(frozen=True)
class FootfallMotion:
    """What a footfall's frames show (image-up frame, metres).

    Attributes
    ----------
    facing : int
        +1 when the toes point toward image +x, −1 toward −x, 0 unknown (no foot keypoints).
    hip_dx_m : float
        Hip displacement along the ground line from heel strike to toe-off.
    duration_s : float
    hip_dx_thirds_m : tuple of 3 float, optional
        Hip displacement over each third of the footfall (NaN where the hip is seen in fewer
        than two of its samples); None: not measured.
    """

    facing: int
    hip_dx_m: float
    duration_s: float
    hip_dx_thirds_m: tuple[float, float, float] | None = None


def _stride_ok(footfalls: list[Footfall], k: int, travel: int, min_stride_m: float) -> bool:
    """Whether the same foot's previous and next footfalls, where seen, are a stride away."""
    leg, x = footfalls[k].leg, footfalls[k].x_m
    before = [f for f in footfalls[:k] if f.leg == leg]
    after = [f for f in footfalls[k + 1:] if f.leg == leg]
    ok_before = not before or travel * (x - before[-1].x_m) >= min_stride_m
    ok_after = not after or travel * (after[0].x_m - x) >= min_stride_m
    return ok_before and ok_after


def classify(footfalls: list[Footfall], motion: list[FootfallMotion], *, leg_length_m: float,
             min_walk_speed_legs: float, min_stride_legs: float) -> list[tuple[str, int]]:
    """Return per footfall (kind, direction ±1 along image x: the travel).

    Kinds: ``forward``, ``backward``, ``standing``, ``shuffle`` or ``incomplete``.

    Parameters
    ----------
    footfalls : list of Footfall
        In order of heel strike.
    motion : list of FootfallMotion
        One per footfall.
    leg_length_m : float
        The leg length the scale maps to (thresholds are in leg lengths).
    min_walk_speed_legs, min_stride_legs : float
        See `keypoints.TrajectoryParams`.
    """
    out = []
    for k, (f, m) in enumerate(zip(footfalls, motion, strict=True)):
        travel = 1 if m.hip_dx_m >= 0 else -1
        facing = m.facing or travel
        if not f.complete:
            kind = "incomplete"
        elif not walking_direction(m, leg_length_m=leg_length_m,
                                   min_walk_speed_legs=min_walk_speed_legs):
            kind = "standing"
        elif facing != travel:
            kind = "backward"
        elif not _stride_ok(footfalls, k, travel, min_stride_legs * leg_length_m):
            kind = "shuffle"
        else:
            kind = FORWARD
        out.append((kind, travel))
    return out


def walking_direction(motion: FootfallMotion, *, leg_length_m: float,
                      min_walk_speed_legs: float) -> int:
    """Return the hip's travel direction along image x (±1), 0 below walking speed.

    Walking speed is ``min_walk_speed_legs`` × ``leg_length_m`` per second over the footfall
    and, where measured, over each third of it, in the same direction.
    """
    speed = min_walk_speed_legs * leg_length_m
    travel = 1 if motion.hip_dx_m >= 0 else -1
    thirds = np.asarray(motion.hip_dx_thirds_m if motion.hip_dx_thirds_m is not None else [])
    thirds = travel * thirds[np.isfinite(thirds)] / (motion.duration_s / 3.0)
    if abs(motion.hip_dx_m) / motion.duration_s < speed or np.any(thirds < speed):
        return 0
    return travel


def facing_sign(heel_x: np.ndarray, toe_x: np.ndarray) -> int:
    """Return the sign of the median toe − heel x (0 when never both seen)."""
    d = toe_x - heel_x
    d = d[np.isfinite(d)]
    return int(np.sign(np.median(d))) if d.size else 0
