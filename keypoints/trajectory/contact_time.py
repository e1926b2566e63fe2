"""Sub-frame contact instants at a stance's ends, from the swing samples next to them (issue 9).

The footfall's events lie within a frame of the true ones, so a stance's first sample may be
taken before the heel lands, its last after the toe has left; lifted by a few millimetres only,
such a sample hides in the keypoints' noise (`contact_ends`), yet it bends the end of the ankle
path and the fitted foot runs long. The swing samples next to the end see the contact coming:
the foot's lowest contact keypoint descends fast and nearly linearly into heel strike, and
rises after toe-off. A hinge through the window of ``swing_samples`` swing and
``stance_samples`` stance samples,

    heel strike:  y(t) = c + s · max(0, t_c − t),      toe-off:  y(t) = c + s · max(0, t − t_c),

fitted by least squares (c the level the point rests at, s > 0 its speed), places the contact
instant t_c to a fraction of a frame (~0.2 frame at 4 mm noise and 0.6 m/s at 25 fps); its
standard error follows from the fit's Jacobian at the solution with the noise SD of the
stance's contact keypoints (`contact_noise_sd`). An end sample before t_c (heel strike) or
after it (toe-off), above the resting level c, is off contact when the hinge with its contact
held at that sample fits worse by more than ``sigmas``² σ² (`contact_gap`, `time_cut`), unless c
lies more than ``sigmas`` of its SDs below the footfall's floor: then the stance side is still
descending (the lowest point sinking as the foot settles): the flat-level hinge fails there.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from keypoints.errors import ParameterError
from keypoints.trajectory.contact_ends import MIN_LEFT
from keypoints.trajectory.footfalls import SIDES, Footfall
from keypoints.trajectory.ground import GroundLine, depth_side
from keypoints.trajectory.legs import PART_KEYS, LegPoints
from keypoints.trajectory.local_ground import CONTACT_KEYS, lowered
from keypoints.trajectory.planted import lowest_height_m, smooth_noise_sd

_GRID = 64  # hinge positions tried per window before the bounded refinement
_MIN_SIDE = 2  # finite samples needed on each side of the window (swing, stance)


@dataclass(frozen=True, kw_only=True)
class ContactTimeParams:
    """The hinge window and the test of `time_cut`.

    Attributes
    ----------
    swing_samples : int
        Swing samples next to the end in the hinge window. 3: over ``fps_25``, ``fps_24``,
        ``human_foot`` × seeds 0–3 the instant's error over its stated SD has an SD of 0.7–1.1
        (2 samples: 0.9–1.0, and fewer in-air samples shown).
    stance_samples : int
        Stance samples next to the end in the window (they give the resting level c).
    sigmas : float
        Contact at an end sample is rejected when the hinge's least RSS with its contact held
        there grows by more than sigmas² σ² (the likelihood-ratio test, χ²₁). 2: a one-sided
        2.3 % false alarm per end sample whose contact is exactly at it (simulated, 6-sample
        window, 4 mm: 1.6–2.2 %); a sample 0.5 frame in the air at 0.6 m/s and 4 mm noise at
        25 fps is found 76 % of the time, 0.3 frame 35 %. The LR test, not t_c ± sigmas SDs:
        the delta-method SD is asymptotic, its tails heavier (84–97 % within 2 SDs: up to 8 %
        false cuts). The same number of c's SDs bounds how far below the floor the resting
        level may lie.
    """

    swing_samples: int = 3
    stance_samples: int = 3
    sigmas: float = 2.0

    def __post_init__(self) -> None:
        if not (self.swing_samples >= _MIN_SIDE and self.stance_samples >= _MIN_SIDE
                and self.sigmas > 0):
            raise ParameterError(f"ContactTimeParams: swing_samples and stance_samples must be "
                                 f">= {_MIN_SIDE} and sigmas > 0, got {self.swing_samples}, "
                                 f"{self.stance_samples}, {self.sigmas}")


@dataclass(frozen=True)
class ContactInstant:
    """A fitted contact instant (heel strike or toe-off).

    Attributes
    ----------
    t_s : float
        The instant t_c (s, the samples' clock).
    sd_s : float
        Its standard error (s).
    level_m : float
        The resting level c of the lowest contact point (m above the footfall's floor).
    level_sd_m : float
        Its standard error (m).
    speed_m_s : float
        Its vertical speed s off the floor (m/s, > 0).
    """

    t_s: float
    sd_s: float
    level_m: float
    level_sd_m: float
    speed_m_s: float


def _hinge_basis(t_s: np.ndarray, tc_s: np.ndarray | float, rising: bool) -> np.ndarray:
    """Return max(0, ±(t − t_c)) with shape (…, m): t − t_c after toe-off, t_c − t before HS."""
    d = np.asarray(t_s)[None, :] - np.atleast_1d(tc_s)[:, None]
    return np.maximum(0.0, d if rising else -d)


def _rss(t_s: np.ndarray, y_m: np.ndarray, tc_s: np.ndarray, rising: bool
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return the residual sum of squares, c and s (each (G,)) of the hinge at each t_c (G,)."""
    u = _hinge_basis(t_s, tc_s, rising)
    m = len(t_s)
    su, suu, sy, suy = u.sum(1), (u * u).sum(1), y_m.sum(), u @ y_m
    det = m * suu - su * su
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(det > 0, (m * suy - su * sy) / det, 0.0)
    c = (sy - s * su) / m
    r = y_m[None, :] - c[:, None] - s[:, None] * u
    return (r * r).sum(1), c, s


def fit_hinge(t_s: np.ndarray, y_m: np.ndarray, *, rising: bool) -> tuple[float, float, float]:
    """Return the least-squares hinge (t_c s, c m, s m/s) through finite samples (m,).

    t_c is searched between the second and the second-last sample, so that two samples at
    least lie on either side: the level c rests on two (with one, a stance whose lowest point
    sinks by noise or by the heel rocker put t_c at its third sample on ``knee_flexion`` seed 1,
    0.07 s late); a grid of 64, then a bounded scalar minimisation in the best cell; c and s
    are linear given t_c.
    """
    lo, hi = t_s[1], t_s[-2]
    grid = np.linspace(lo, hi, _GRID)
    k = int(np.argmin(_rss(t_s, y_m, grid, rising)[0]))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, _GRID - 1)]
    best = minimize_scalar(lambda tc: float(_rss(t_s, y_m, np.array([tc]), rising)[0][0]),
                           bounds=(a, b), method="bounded",
                           options={"xatol": 1e-6 * max(hi - lo, 1e-9)})
    tc = float(best.x)
    _, c, s = _rss(t_s, y_m, np.array([tc]), rising)
    return tc, float(c[0]), float(s[0])


def hinge_sd(t_s: np.ndarray, tc_s: float, speed_m_s: float, sigma_m: float, *,
             rising: bool) -> tuple[float, float]:
    """Return the standard errors of t_c (s) and of c (m): σ² (JᵀJ)⁻¹ of (c, s, t_c) at the fit.

    ∂y/∂t_c is s before heel strike and −s after toe-off, 0 on the resting side; (inf, inf)
    when the Jacobian is singular (all samples on one side).
    """
    u = _hinge_basis(t_s, tc_s, rising)[0]
    dtc = np.where(u > 0, -speed_m_s if rising else speed_m_s, 0.0)
    jac = np.column_stack([np.ones_like(u), u, dtc])
    info = jac.T @ jac
    if np.linalg.matrix_rank(info) < 3:
        return float("inf"), float("inf")
    cov = np.linalg.inv(info)
    return float(sigma_m * np.sqrt(cov[2, 2])), float(sigma_m * np.sqrt(cov[0, 0]))


def contact_instant(t_s: np.ndarray, y_m: np.ndarray, sigma_m: float, *, rising: bool
                    ) -> ContactInstant | None:
    """Return the contact instant of one end's window, or None if the samples cannot place it.

    Parameters
    ----------
    t_s : ndarray, shape (m,)
        Sample times (s), increasing: swing then stance samples at heel strike (``rising``
        False), stance then swing at toe-off (``rising`` True).
    y_m : ndarray, shape (m,)
        The lowest contact keypoint's height above the footfall's floor (m), NaN where unseen.
    sigma_m : float
        The keypoints' noise SD (m; `contact_noise_sd`).
    rising : bool

    Returns
    -------
    ContactInstant or None
        None with fewer than 4 finite samples, a non-finite ``sigma_m``, or a point that does
        not move off the floor on the swing side (s ≤ 0).
    """
    ok = np.isfinite(y_m)
    if ok.sum() < 2 * _MIN_SIDE or not np.isfinite(sigma_m):
        return None
    t, y = np.asarray(t_s, dtype=float)[ok], np.asarray(y_m, dtype=float)[ok]
    tc, c, s = fit_hinge(t, y, rising=rising)
    if not s > 0:
        return None
    sd_s, level_sd_m = hinge_sd(t, tc, s, sigma_m, rising=rising)
    return ContactInstant(t_s=tc, sd_s=sd_s, level_m=c, level_sd_m=level_sd_m, speed_m_s=s)


def contact_noise_sd(points_m: Mapping[str, np.ndarray]) -> float:
    """Return the largest noise SD (m) of the stance's contact keypoints' heights (NaN if none).

    The lowest point in swing is one keypoint (the heel, or a toe) with that keypoint's noise;
    the stance's lowest-point series, a minimum over several, understates it (``noise_2``: 6.3
    against 6.7–8.1 mm per keypoint).
    """
    sds = [smooth_noise_sd(np.asarray(points_m[k])[:, 1]) for k in CONTACT_KEYS if k in points_m]
    sds = [v for v in sds if np.isfinite(v)]
    return max(sds) if sds else float("nan")


def contact_gap(t_s: np.ndarray, y_m: np.ndarray, at_s: float, *, rising: bool) -> float:
    """Return how much the hinge's least RSS grows (m²) when its contact must include ``at_s``.

    The likelihood-ratio test of "the foot is on the floor at ``at_s``": the least residual
    sum of squares with t_c ≤ ``at_s`` (heel strike; t_c ≥ ``at_s`` at toe-off) less the
    unconstrained least; over σ² it is χ²₁ under that hypothesis. The constrained least is the
    smallest over 64 positions from the window's bound to ``at_s``: exact when the RSS profile
    is unimodal (its least then lies at ``at_s``, on the grid), else it may overstate the gap
    by the grid's step (≤ 1/32 frame).

    Parameters
    ----------
    t_s, y_m : ndarray, shape (m,)
        The window (`contact_instant`), finite heights only used.
    at_s : float
        The time tested (s).
    rising : bool
    """
    ok = np.isfinite(y_m)
    t, y = np.asarray(t_s, dtype=float)[ok], np.asarray(y_m, dtype=float)[ok]
    tc, _, _ = fit_hinge(t, y, rising=rising)
    best = float(_rss(t, y, np.array([tc]), rising)[0][0])
    lo, hi = (max(at_s, t[1]), t[-2]) if rising else (t[1], min(at_s, t[-2]))
    if hi < lo:
        return float("inf")
    return max(float(_rss(t, y, np.linspace(lo, hi, _GRID), rising)[0].min()) - best, 0.0)


def _off_floor(t_s: np.ndarray, y_m: np.ndarray, i: int, instant: ContactInstant | None, *,
               sigma_m: float, sigmas: float, rising: bool) -> bool:
    """Whether window sample ``i`` is off contact (see `time_cut`)."""
    if instant is None or not (np.isfinite(y_m[i]) and y_m[i] > instant.level_m):
        return False
    if instant.level_m < -sigmas * instant.level_sd_m:  # the resting side still descends
        return False
    if not (t_s[i] > instant.t_s if rising else t_s[i] < instant.t_s):
        return False
    return contact_gap(t_s, y_m, float(t_s[i]), rising=rising) > (sigmas * sigma_m) ** 2


@dataclass(frozen=True)
class SwingSide:
    """The swing samples next to one end of a stance, in its ground frame.

    Attributes
    ----------
    t_s : ndarray, shape (k,)
        Their times (s), increasing.
    points_m : dict of str to ndarray, shape (k, 2)
        The same foot's contact keypoints (x forward, y up from the footfall's floor, m).
    """

    t_s: np.ndarray
    points_m: dict[str, np.ndarray]


def swing_side(legs: Mapping[str, LegPoints], fall: Footfall, end: int, *, ground: GroundLine,
               t_s: np.ndarray, px_per_m: float, direction: int, floor_m: float,
               samples: int = ContactTimeParams().swing_samples) -> SwingSide:
    """Return the swing samples before (``end`` 0) or after (-1) a footfall, in its frame.

    Parameters
    ----------
    legs : mapping of str to LegPoints
        The labelled legs (image-up px); the label holding the foot at that end is used.
    fall : Footfall
        The footfall (its rows [start, stop), per-sample label ``side``).
    end : int
        0 for the heel-strike end, -1 for the toe-off end.
    ground : GroundLine
    t_s : ndarray, shape (n,)
        The recording's sample times (s).
    px_per_m : float
        The stance's scale.
    direction : int
        Its walking direction (±1, image x).
    floor_m : float
        Its footfall's floor (`local_ground.footfall_ground_m`), taken off the heights.
    samples : int
        How many (fewer at the recording's edges).
    """
    rows = np.arange(max(fall.start - samples, 0), fall.start) if end == 0 else \
        np.arange(fall.stop, min(fall.stop + samples, len(t_s)))
    leg = legs[SIDES[int(fall.side[end])]]
    flip = np.array([float(direction), 1.0])
    side = depth_side(fall.leg, direction)
    points = {PART_KEYS[name]: ground.to_ground(leg.contacts[rows, j], side) / px_per_m * flip
              for j, name in enumerate(leg.contact_names)}
    return SwingSide(t_s=t_s[rows], points_m=lowered(points, floor_m))


def _contact_low_m(points_m: Mapping[str, np.ndarray], m: int) -> np.ndarray:
    """Return the lowest contact keypoint's height (m,), NaN where none is seen (no ankle).

    `planted.lowest_height_m` on the heel and toes alone: in swing no toe rests on the floor
    to place the heelless ankle's flat-foot height.
    """
    return lowest_height_m({k: v for k, v in points_m.items() if k in CONTACT_KEYS}, m)


def time_cut(t_s: np.ndarray, points_m: Mapping[str, np.ndarray], before: SwingSide,
             after: SwingSide, params: ContactTimeParams) -> tuple[int, int]:
    """Return the stance samples (first, last) off contact by the sub-frame contact instants.

    The heel-strike window is the last ``swing_samples`` of ``before`` and the first
    ``stance_samples`` of the stance, the toe-off window the stance's last and ``after``'s
    first. An end sample is off contact when the fitted instant lies beyond it, its lowest
    point stands above the resting level c, c is not more than ``sigmas`` SDs below the floor,
    and contact at it is rejected at ``sigmas`` (`contact_gap` > sigmas² σ²). t_c keeps two
    samples on either side: at most one sample is cut at each end. The heel-strike end is
    tested only with a heel keypoint (the toes land after the heel: the instant would be late).

    Parameters
    ----------
    t_s : ndarray, shape (m,)
        The stance's sample times (s).
    points_m : mapping of str to ndarray, shape (m, 2)
        Its keypoints in the ground frame (y up from the footfall's floor, m).
    before, after : SwingSide
        The swing samples before its first and after its last sample.
    params : ContactTimeParams
    """
    low = _contact_low_m(points_m, len(t_s))
    sigma = contact_noise_sd(points_m)
    k, j = params.swing_samples, min(params.stance_samples, len(t_s))
    first = last = 0
    if "heel" in points_m and len(before.t_s):
        tw = np.r_[before.t_s[-k:], t_s[:j]]
        yw = np.r_[_contact_low_m(before.points_m, len(before.t_s))[-k:], low[:j]]
        strike = contact_instant(tw, yw, sigma, rising=False)
        first = int(_off_floor(tw, yw, len(tw) - j, strike, sigma_m=sigma,
                               sigmas=params.sigmas, rising=False))
    if len(after.t_s):
        tw = np.r_[t_s[-j:], after.t_s[:k]]
        yw = np.r_[low[-j:], _contact_low_m(after.points_m, len(after.t_s))[:k]]
        off = contact_instant(tw, yw, sigma, rising=True)
        last = int(_off_floor(tw, yw, j - 1, off, sigma_m=sigma, sigmas=params.sigmas,
                              rising=True))
    return first, last


def merged_cut(m: int, *cuts: tuple[int, int]) -> tuple[int, int]:
    """Return the larger cut at each end of an m-sample stance, (0, 0) if < 5 would be left.

    The height rule (`contact_ends.off_contact_ends`) and the contact-time rule (`time_cut`)
    each show samples the other misses.
    """
    first, last = (max(c[i] for c in cuts) if cuts else 0 for i in (0, 1))
    return (first, last) if m - first - last >= MIN_LEFT else (0, 0)
