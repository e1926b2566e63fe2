"""Gait-event helpers: light robust smoothing and the Zeni et al. (2008) cross-check.

Events are found on lightly smoothed data only (a running median over ±1/30 s per seen
segment, `running_median` with `keypoints.trajectory.foot_state.median_half_width`: 3 samples
at 30 fps, none at 15; it removes single-frame outliers and swaps but moves no edge), never on
a filter across the events. The foot-contact events (`keypoints.trajectory.footfalls`)
decide; Zeni's kinematic method — heel strike at the heel's largest forward excursion from
the pelvis, toe-off at the toe's largest backward excursion — is the cross-check, and its
disagreement (frames) is recorded per stance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from keypoints.tracking.filtering import finite_runs
from keypoints.trajectory.foot_state import SPEED_BASE_S, FootState
from keypoints.trajectory.footfalls import Footfall

_WINDOW_FRACTION = 0.35


def running_median(values: np.ndarray, half: int) -> np.ndarray:
    """Return a (2·half + 1)-sample running median along axis 0 within each fully seen segment.

    Samples closer than ``half`` to a segment's end keep their values.

    Parameters
    ----------
    values : ndarray, shape (n, ...)
        NaN where unseen; each trailing column is treated apart.
    half : int
        Half-width in samples, ≥ 0 (0: the values unchanged, `median_half_width` at 15 fps).
    """
    if half == 0:
        return np.array(values, dtype=float)
    width = 2 * half + 1
    flat = values.reshape(len(values), -1).astype(float)
    out = flat.copy()
    for j in range(flat.shape[1]):
        for a, b in finite_runs(flat[:, j]):
            if b - a >= width:
                windows = np.lib.stride_tricks.sliding_window_view(flat[a:b, j], width)
                out[a + half:b - half, j] = np.median(windows, axis=-1)
    return out.reshape(values.shape)


def white_speed_noise_m_s(state: FootState) -> float:
    """Return the SD of `FootState.lowest_speed_m_s` that white keypoint noise gives.

    The noise SD σ is 1.4826 MAD of the ankles' second differences / √6; the speed over ±k
    samples, k = round(0.05 s × rate), then has SD σ√2 / (2k / rate).
    """
    d2 = np.diff(state.ankle_x_m, n=2, axis=0)
    d2 = d2[np.isfinite(d2)]
    if d2.size == 0:
        return 0.0
    sigma = 1.4826 * float(np.median(np.abs(d2))) / np.sqrt(6.0)
    k = max(int(round(SPEED_BASE_S * state.rate_hz)), 1)
    return sigma * np.sqrt(2.0) * state.rate_hz / (2 * k)


def ground_speed_noise_m_s(state: FootState, contact_height_m: float) -> float:
    """Return the spread of `FootState.lowest_speed_m_s` on the ground, from the data.

    Most samples of a foot below the contact height are planted, where the true speed is
    small: their lower quartile ÷ 0.319 (a folded normal's lower quartile is 0.319 σ; the
    quartile, not the median, so that swing samples near the ground do not count). Real
    keypoints (smoothed by the estimator, gliding back after a swap) need this: their second
    differences understate how much a planted foot's points wander.
    """
    with np.errstate(invalid="ignore"):
        low = state.height_m < contact_height_m
    speed = state.lowest_speed_m_s()[low]
    speed = speed[np.isfinite(speed)]
    return float(np.percentile(speed, 25.0)) / 0.319 if speed.size else 0.0


@dataclass(frozen=True)
class ZeniCheck:
    """Zeni's events near one stance's, as offsets in frames (Zeni − foot contact).

    Attributes
    ----------
    heel_strike_frames, toe_off_frames : int or None
        None when the extreme lies at the edge of the search window (no clear extreme).
    """

    heel_strike_frames: int | None
    toe_off_frames: int | None


def _extreme(signal: np.ndarray, centre: int, half: int, largest: bool) -> int | None:
    """Return the offset from ``centre`` of the signal's extreme within ±half, None at an edge."""
    a, b = max(centre - half, 0), min(centre + half + 1, len(signal))
    window = signal[a:b]
    if not np.isfinite(window).any():
        return None
    k = int(np.nanargmax(window) if largest else np.nanargmin(window))
    if k in (0, len(window) - 1):
        return None
    return a + k - centre


def zeni_check(fall: Footfall, heel_fx: np.ndarray, toe_fx: np.ndarray, pelvis_fx: np.ndarray
               ) -> ZeniCheck:
    """Cross-check one footfall's events with Zeni et al. (2008).

    Parameters
    ----------
    fall : Footfall
    heel_fx, toe_fx, pelvis_fx : ndarray, shape (n,)
        Forward x (walking direction applied) of the footfall's labelled heel and toe, and of
        the pelvis (mid-hip), over the whole clip, lightly smoothed (`running_median` over ±1/30 s).
    """
    half = max(int(round(_WINDOW_FRACTION * (fall.stop - fall.start))), 2)
    hs = _extreme(heel_fx - pelvis_fx, fall.start, half, largest=True)
    to = _extreme(toe_fx - pelvis_fx, fall.stop - 1, half, largest=False)
    return ZeniCheck(heel_strike_frames=hs, toe_off_frames=to)
