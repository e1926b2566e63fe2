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

import warnings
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


def frame_direction(x_px: np.ndarray, rate_hz: float, walk_px_s: float,
                    facing_px: np.ndarray | None = None, half_s: float = 0.25) -> np.ndarray:
    """Return per frame the way the walker faces along image x: +1 or −1, shape (n,).

    With foot keypoints, the sign of the toe − heel x (``facing_px``) after a running median
    over ±2·``half_s`` (over what is seen of it, shorter at the ends): walking backward the
    walker still faces the same way and the legs keep their depth sides; only a turn swaps
    them. Without, the sign of the hip's x travel over ±``half_s`` where it moves at least
    half the walking speed ``walk_px_s``. Frames with neither (standing, unseen) take the
    nearest known frame's (all +1 when none is known).

    Parameters
    ----------
    x_px : ndarray, shape (n,)
        The hip centre's x along the ground line (px, image direction), NaN where unseen.
    rate_hz : float
    walk_px_s : float
        The walker's speed (`keypoints.trajectory.walk_motion.walking_speed_px_s`; NaN: any travel).
    facing_px : ndarray, shape (n,), optional
        Toe x − heel x per frame (px, the feet's mean), NaN where unseen.
    """
    n, k = len(x_px), max(int(round(half_s * rate_hz)), 1)
    if facing_px is not None and np.isfinite(facing_px).any():
        padded = np.r_[np.full(2 * k, np.nan), facing_px, np.full(2 * k, np.nan)]
        windows = np.lib.stride_tricks.sliding_window_view(padded, 4 * k + 1)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # a window with no foot seen: NaN
            sign = np.sign(np.nanmedian(windows, axis=1))
    else:
        travel = np.zeros(n)
        if n > 2 * k:
            travel[k:n - k] = x_px[2 * k:] - x_px[:-2 * k]
        bound = 0.5 * walk_px_s * 2 * k / rate_hz if np.isfinite(walk_px_s) else 0.0
        with np.errstate(invalid="ignore"):
            sign = np.where(np.abs(travel) > bound, np.sign(travel), 0.0)
    sign = _nearest_filled(np.where(sign == 0, np.nan, sign))
    return np.where(np.isfinite(sign), sign, 1.0).astype(int)


def _nearest_filled(values: np.ndarray) -> np.ndarray:
    """Return ``values`` (n,) with each NaN replaced by the nearest finite value (NaN if none)."""
    known = np.flatnonzero(np.isfinite(values))
    if not known.size:
        return values
    at = np.arange(len(values))
    right = np.clip(np.searchsorted(known, at), 0, known.size - 1)
    left = np.clip(right - 1, 0, known.size - 1)
    nearest = np.where(np.abs(known[left] - at) <= np.abs(known[right] - at),
                       known[left], known[right])
    return np.asarray(values[nearest])


def facing_sign(heel_x: np.ndarray, toe_x: np.ndarray) -> int:
    """Return the sign of the median toe − heel x (0 when never both seen)."""
    d = toe_x - heel_x
    d = d[np.isfinite(d)]
    return int(np.sign(np.median(d))) if d.size else 0
