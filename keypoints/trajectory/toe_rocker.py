"""Toe-off without a toe point: the last sample at which the ankle still rolls (issue 9).

With no toe keypoint (COCO-18, converted COCO-17 models, ``ankles_only``) a footfall ends
where the ankle leaves its stance height and speed: at heel-off, 0.2 s before the toe leaves
the floor at 30 fps (6–7 frames early); the toe rocker, the last part of the ankle path, is
lost. The ankle still shows it. While any point of the foot bears weight, the foot (rigid with
the leg line, DESIGN §3) rolls without slip on the floor, whatever its shape: the ankle's
velocity is ω × (A − C) with the contact C on the floor, so its forward displacement is

    dx_A = (y_A + h) dθ                                                    (paper Eq. 8)

with θ the leg angle (hip–ankle line), y_A the ankle's height above the ground line the
keypoints give and h that line's height above the floor the foot rolls on (unknown without
foot points, fitted from the footfall's own samples). Once the toe is off, the swing ankle
accelerates forward at ~25 m/s² and leaves that path within a frame. The rolling residual

    R_k = x_k − a − h θ_k − Σ_{i<k} ½ (y_i + y_{i+1}) (θ_{i+1} − θ_i)

(a, h by least squares over the footfall's samples) stays within the keypoint noise while the
foot rolls: the toe-off is the last sample before the first ``confirm`` consecutive samples
whose |R| exceeds ``sigmas`` robust SDs of the footfall's residuals (a single noisy sample
does not end the stance; the swing's departure grows, 14 mm a frame after toe-off, 55 mm two
frames after, so it is confirmed at once). Events are placed on the lightly smoothed track
(`events.running_median`: a running median leaves the monotone x and θ of stance and early
swing as they are). The extension samples take, one by one, the label whose ankle lies
nearer the previous one (the other foot is a step ahead at this time).

Zeni et al. (2008) with the ankle for the toe (its most posterior position relative to the
pelvis) is the cross-check; it decides only where the rolling test cannot (the hip unseen, no
departure within ``max_rocker_s``), and the footfall's own end stays where neither can.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from keypoints.errors import ParameterError
from keypoints.trajectory.events import ZeniCheck, running_median, zeni_check
from keypoints.trajectory.foot_state import median_half_width
from keypoints.trajectory.footfalls import SIDES, Footfall
from keypoints.trajectory.ground import GroundLine, depth_side
from keypoints.trajectory.legs import LegPoints
from keypoints.trajectory.planted import smooth_noise_sd

ROLLING = "ankle rolling: the ankle leaves its rolling path (no toe point)"
ZENI = "Zeni et al. 2008: the ankle's most posterior position relative to the pelvis " \
       "(no toe point)"
FOOTFALL = "foot contact: ankle leaves the ground"
_MAD_TO_SD = 1.4826
_MIN_FIT = 5  # footfall samples needed to fit a and h


@dataclass(frozen=True, kw_only=True)
class ToeRockerParams:
    """The search for the toe-off past a toe-less footfall's end.

    Attributes
    ----------
    max_rocker_s : float
        Longest toe rocker searched (s) past the footfall's last sample: heel-off to toe-off
        lasts ~0.2 s in walking (the generator's human foot: 0.2–0.23 s).
    sigmas : float
        Robust SDs of the footfall's rolling residuals beyond which a sample is off the path.
        3: a Gaussian sample passes it with probability 0.27 %, and ``confirm`` needs two.
    confirm : int
        Consecutive off-path samples that end the rolling.
    floor_px : float
        Lower bound (px) of the residual SD: noise-free data round to a few tenths of a pixel.
    """

    max_rocker_s: float = 0.35
    sigmas: float = 3.0
    confirm: int = 2
    floor_px: float = 0.5

    def __post_init__(self) -> None:
        if not (self.max_rocker_s > 0 and self.sigmas > 0 and self.confirm >= 1
                and self.floor_px > 0):
            raise ParameterError("ToeRockerParams: max_rocker_s, sigmas and floor_px must be "
                                 f"> 0 and confirm >= 1, got {self}")


@dataclass(frozen=True)
class ToeOff:
    """A toe-less footfall's toe-off.

    Attributes
    ----------
    fall : Footfall
        The footfall, its ``stop`` moved to one past the toe-off sample (extension samples
        labelled in ``side``).
    method : str
        Which rule decided it: `ROLLING`, `ZENI` or `FOOTFALL`.
    zeni : ZeniCheck
        Zeni's events (ankle for heel and toe) as offsets from the decided ones.
    """

    fall: Footfall
    method: str
    zeni: ZeniCheck


def rolling_residual(ankle_px: np.ndarray, hip_px: np.ndarray, fit: int) -> np.ndarray:
    """Return the rolling residual R (k,) of an ankle path (px, NaN where unseen).

    Parameters
    ----------
    ankle_px, hip_px : ndarray, shape (k, 2)
        The stance leg's ankle and hip in the forward ground frame (x along the walk, y up;
        any unit, any constant height offset: h absorbs it).
    fit : int
        The first ``fit`` samples (the footfall's) fit a and h.

    Returns
    -------
    ndarray, shape (k,)
        NaN where the ankle or hip is unseen, and everywhere when fewer than 5 of the fit
        samples are seen.
    """
    ok = np.isfinite(ankle_px).all(axis=1) & np.isfinite(hip_px).all(axis=1)
    out = np.full(len(ankle_px), np.nan)
    rows = np.flatnonzero(ok)
    if int((rows < fit).sum()) < _MIN_FIT:
        return out
    a, h = ankle_px[rows], hip_px[rows]
    theta = np.arctan2(h[:, 0] - a[:, 0], h[:, 1] - a[:, 1])
    lifted = np.concatenate([[0.0], np.cumsum(0.5 * (a[1:, 1] + a[:-1, 1]) * np.diff(theta))])
    target = a[:, 0] - lifted
    inside = rows < fit
    design = np.column_stack([np.ones(len(rows)), theta])
    keep = inside.copy()
    for _ in range(2):  # least squares, then without the residuals beyond 3 robust SDs
        coef = np.linalg.lstsq(design[keep], target[keep], rcond=None)[0]
        r = target - design @ coef
        spread = _MAD_TO_SD * float(np.median(np.abs(r[inside])))
        keep = inside & (np.abs(r) <= 3.0 * spread + 1e-12)
        if keep.sum() < _MIN_FIT:
            keep = inside
    out[rows] = r
    return out


def rocker_end(residual: np.ndarray, fit: int, noise_px: float, params: ToeRockerParams
               ) -> int | None:
    """Return the samples past ``fit`` that still roll, None when no departure is confirmed.

    A candidate is off the path when its residual exceeds the median of the last three
    samples kept (the path's local level: a slight misfit of h drifts R slowly over the toe
    rocker) by ``sigmas`` SDs — forward only, as the swing ankle overtakes the rolling one —
    and so does each of the next ``confirm`` − 1, each by ``sigmas`` SDs more than the one
    before: the swing's departure grows with the square of the time (3.5, 14, 31, 55 mm at
    0.5, 1, 1.5, 2 frames past toe-off at 25 m/s² and 30 fps), noise does not.

    Parameters
    ----------
    residual : ndarray, shape (k,)
        `rolling_residual`; samples ``fit``… are the candidates.
    fit : int
        The footfall's samples.
    noise_px : float
        The SD: the larger of the ankle's raw noise (`smooth_noise_sd`) and the footfall's
        robust residual SD, at least ``floor_px``.
    params : ToeRockerParams
    """
    kept = list(residual[:fit][np.isfinite(residual[:fit])])
    if len(kept) < _MIN_FIT:
        return None
    level = params.sigmas * noise_px
    for j in range(fit, len(residual) - params.confirm + 1):
        ahead = np.nan_to_num(residual[j:j + params.confirm] - float(np.median(kept[-3:])),
                              nan=np.inf)
        with np.errstate(invalid="ignore"):  # inf − inf: an unseen run ends the rolling too
            growing = ~(np.diff(ahead) <= level)
        if (ahead > level).all() and growing.all():
            return _last_contact(ahead, j) - fit + 1
        if np.isfinite(residual[j]):
            kept.append(float(residual[j]))
    return None


def _last_contact(ahead: np.ndarray, j: int) -> int:
    """Return the last sample in contact before the departure confirmed at sample ``j``.

    The departure grows as ½ a (t − t_c)² (the ankle's forward acceleration jumps at toe-off;
    the generator's: 25 m/s² with the velocity continuous), so √D is linear in t through
    samples j and j + 1: their line meets 0 at the toe-off t_c. The last sample at or before
    t_c, within the two before ``j`` (j − 1 when the two do not place it): as with a toe
    point, the toe-off is the last sample in contact. The nearest one instead (up to half a
    frame in the air, 3.5 mm forward and up) ran the fitted feet 63 mm long at the toe on
    ``ankles_only`` seed 0 (`contact_ends`: an end sample in the air bends the path's end).
    """
    if len(ahead) < 2 or not np.isfinite(ahead[:2]).all():
        return j - 1
    root = np.sqrt(ahead[:2])
    tau = float(root[0] / (root[1] - root[0]))  # frames from t_c to sample j, > 0
    return int(np.clip(np.floor(j - tau), j - 2, j - 1))


def residual_sd(residual: np.ndarray, ankle_x_px: np.ndarray, fit: int, floor_px: float
                ) -> float:
    """Return the SD of `rocker_end`: raw ankle noise or footfall residual spread, floored.

    Parameters
    ----------
    residual : ndarray, shape (k,)
    ankle_x_px : ndarray, shape (k,)
        The ankle's unsmoothed forward x.
    fit : int
    floor_px : float
    """
    inside = residual[:fit][np.isfinite(residual[:fit])]
    spread = _MAD_TO_SD * float(np.median(np.abs(inside - np.median(inside)))) \
        if inside.size else 0.0
    raw = smooth_noise_sd(ankle_x_px[:fit])
    return max(spread, raw if np.isfinite(raw) else 0.0, floor_px)


def rocker_extra(ankle_px: np.ndarray, hip_px: np.ndarray, fit: int, rate_hz: float,
                 params: ToeRockerParams) -> int | None:
    """Return the samples past a footfall that still roll (`rocker_end`), None if undecided.

    Parameters
    ----------
    ankle_px, hip_px : ndarray, shape (k, 2)
        The stance leg's ankle and hip, forward ground frame (px), unsmoothed: the footfall's
        ``fit`` samples, then the candidates. Lightly smoothed here (`running_median`).
    fit : int
    rate_hz : float
    params : ToeRockerParams
    """
    half = median_half_width(rate_hz)
    residual = rolling_residual(running_median(ankle_px, half), running_median(hip_px, half),
                                fit)
    return rocker_end(residual, fit, residual_sd(residual, ankle_px[:, 0], fit,
                                                 params.floor_px), params)


def _follow(legs: dict[str, LegPoints], fall: Footfall, extra: int) -> np.ndarray:
    """Return the labels (extra,) past the footfall: each the nearer to the previous ankle."""
    ankles = np.stack([legs[s].ankle for s in SIDES])  # (2, n, 2)
    side = int(fall.side[-1])
    last = ankles[side, fall.stop - 1]
    out = np.zeros(extra, dtype=int)
    for i in range(extra):
        d = np.linalg.norm(ankles[:, fall.stop + i] - last, axis=-1)
        if np.isfinite(d).any():
            side = int(np.nanargmin(d))
            last = ankles[side, fall.stop + i]
        out[i] = side
    return out


def _forward(ground: GroundLine, xy: np.ndarray, side: str | None, direction: int) -> np.ndarray:
    """Image-up px → the forward ground frame (px, x along the walk)."""
    return ground.to_ground(xy, side) * np.array([float(direction), 1.0])


def toe_off(legs: dict[str, LegPoints], fall: Footfall, direction: int, *, ground: GroundLine,
            pelvis: np.ndarray, rate_hz: float, params: ToeRockerParams | None = None
            ) -> ToeOff:
    """Return a toe-less footfall's toe-off: rolling test, else Zeni's, else the footfall's.

    Parameters
    ----------
    legs : dict of str to LegPoints
    fall : Footfall
        Its ``stop``: one past the last planted sample (heel-off without a toe point).
    direction : int
        ±1, image x.
    ground : GroundLine
    pelvis : ndarray, shape (n, 2)
        Mid-hip, image-up px.
    rate_hz : float
    params : ToeRockerParams, optional
    """
    params = params or ToeRockerParams()
    n = len(pelvis)
    span = min(int(np.ceil(params.max_rocker_s * rate_hz)) + params.confirm, n - fall.stop)
    side = np.concatenate([fall.side, _follow(legs, fall, max(span, 0))])
    rows = np.arange(fall.start, fall.start + len(side))
    half = median_half_width(rate_hz)
    frame = depth_side(fall.leg, direction)
    ankle = _forward(ground, np.stack([legs[s].ankle for s in SIDES])[side, rows], frame,
                     direction)
    hip = _forward(ground, np.stack([legs[s].hip for s in SIDES])[side, rows], frame,
                   direction)
    m = fall.stop - fall.start
    extra = rocker_extra(ankle, hip, m, rate_hz, params)
    method = ROLLING
    labels = np.concatenate([np.full(fall.start, side[0]), side,
                             np.full(n - fall.start - len(side), side[-1])])
    whole = _forward(ground, np.stack([legs[s].ankle for s in SIDES])[labels, np.arange(n)],
                     frame, direction)
    ankle_fx = running_median(whole[:, 0], half)
    pelvis_fx = running_median(_forward(ground, pelvis, None, direction)[:, 0], half)
    if extra is None:
        check = zeni_check(fall, ankle_fx, ankle_fx, pelvis_fx)
        late = check.toe_off_frames
        extra, method = (late, ZENI) if late is not None and 0 < late <= span else (0, FOOTFALL)
    out = replace(fall, stop=fall.stop + extra, side=side[:m + extra])
    return ToeOff(fall=out, method=method, zeni=zeni_check(out, ankle_fx, ankle_fx, pelvis_fx))
