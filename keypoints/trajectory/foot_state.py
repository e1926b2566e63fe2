"""The per-frame state of the two labelled feet, and the speeds and "one foot" test on it.

What :mod:`keypoints.trajectory.footfalls` reads to find planted feet: each label's contact
points and ankle along its ground line, each foot's lowest point's height and speed along the
ground (a speed tolerant of label swaps, `tolerant_speed`), and the samples where the pose
estimator put both labels on one foot (`one_foot`, OpenPose's "ghost" far leg).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from keypoints.nanstats import nanmedian

SPEED_BASE_S = 0.05
"""Half-window of `tolerant_speed` (s): keypoint noise is not taken for motion over ±0.05 s."""


@dataclass(frozen=True, kw_only=True)
class FootState:
    """Per-frame state of the two labelled feet (index 0 = ``L``, 1 = ``R``).

    Attributes
    ----------
    contact_xy_m : ndarray, shape (n, 2, P, 2)
        Contact points (heel, toes; or the ankle) along and above the leg's ground line
        (image direction; NaN where unseen).
    ankle_x_m : ndarray, shape (n, 2)
        Ankle x along the ground line.
    rate_hz : float
    one_foot : ndarray of bool, shape (n,), or None
        Samples whose two labels lie on one foot (`one_foot`); None: not known.
    """

    contact_xy_m: np.ndarray
    ankle_x_m: np.ndarray
    rate_hz: float
    one_foot: np.ndarray | None = None

    @property
    def height_m(self) -> np.ndarray:
        """Height (n, 2) of each foot's lowest contact point (NaN where none is seen)."""
        y = self.contact_xy_m[..., 1]
        low = np.min(np.where(np.isnan(y), np.inf, y), axis=2)
        return np.where(np.isinf(low), np.nan, low)

    def lowest_speed_m_s(self) -> np.ndarray:
        """Speed (n, 2) along the ground of each foot's lowest contact point (`tolerant_speed`)."""
        x, y = self.contact_xy_m[..., 0], self.contact_xy_m[..., 1]
        speed = np.stack([tolerant_speed(x[:, :, p], self.rate_hz) for p in range(x.shape[2])],
                         axis=2)
        lowest = np.argmin(np.where(np.isnan(y), np.inf, y), axis=2)
        return np.take_along_axis(speed, lowest[..., None], axis=2)[..., 0]

    def two_feet_seen(self) -> np.ndarray:
        """Whether each sample (n,) shows two feet: both labels seen, not on one foot."""
        both = np.isfinite(self.height_m).all(axis=1)
        return both if self.one_foot is None else both & ~self.one_foot


def one_foot(contacts_px: np.ndarray, ankles_px: np.ndarray, same_px: float) -> np.ndarray:
    """Whether both labels (n,) lie on one foot, in the image.

    OpenPose's "ghost" puts the far leg's labels on the near leg while it is hidden behind it
    (3–8 frames around a crossing): both labels are seen, on one foot. They are on one foot
    when the median of their contact points' and ankles' distances is below ``same_px`` (two
    real feet passing each other differ by the swing foot's lift; a rare false "one foot" only
    lets a footfall bridge a crossing, no swing). In pixels: the legs' ground frames differ by
    their scales and lines, so the same pixel is not the same metre for both labels.

    Parameters
    ----------
    contacts_px : ndarray, shape (n, 2, P, 2)
        Both labels' contact points (L, R), px, before outlier removal (the Hampel filter
        fills a ghost's first frame between the feet); NaN where unseen.
    ankles_px : ndarray, shape (n, 2, 2)
        Both labels' ankles, px.
    same_px : float
        The distance below which two points are one.
    """
    apart = np.concatenate([np.linalg.norm(contacts_px[:, 0] - contacts_px[:, 1], axis=-1),
                            np.linalg.norm(ankles_px[:, 0] - ankles_px[:, 1], axis=-1)[:, None]],
                           axis=1)
    with np.errstate(invalid="ignore"):
        return np.asarray(nanmedian(apart, axis=1) < same_px)


def median_half_width(rate_hz: float) -> int:
    """Return the half-width (samples) of a running median over ±1/30 s: 1 at 30 fps, 2 at 60.

    A fixed duration, not a fixed sample count: at 60 fps a 3-sample median spans half the
    time, keeps twice the noisy samples around an event, and the first one that passes a
    threshold comes earlier (heel strikes 3 frames early at 3 px noise). The nearest whole
    number of samples, a half rounded down: at 15 fps and below a neighbour lies 1/15 s
    away, twice the span, and a 3-sample median there reached across a heel strike
    (sports2d_demo4 at 15 fps: the stances' first and last samples lost, the foot +149 mm);
    there it is 0, no median.
    """
    return int(np.ceil(rate_hz / 30.0 - 0.5))


def tolerant_speed(x_m: np.ndarray, rate_hz: float) -> np.ndarray:
    """Return |dx/dt| (n, 2) of each foot, each end matched to the nearer foot.

    Over ±k samples, k = round(0.05 s × rate) ≥ 1, so keypoint noise is not taken for motion;
    a foot whose label is swapped at t ± k is compared with the other label there; the median
    of this speed at t − 1, t, t + 1 ignores one outlying frame, where a frame lies within
    the running medians' 1/30 s (`median_half_width` ≥ 1; not at 15 fps: the median reached
    ±0.13 s there, and a foot that landed 0.1 s before was still moving).
    """
    n = len(x_m)
    k = max(int(round(SPEED_BASE_S * rate_hz)), 1)
    out = np.full(x_m.shape, np.nan)
    if n <= 2 * k:
        return out
    centre = x_m[k:n - k]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # no foot seen at t ± k: NaN
        ahead = np.nanmin(np.abs(x_m[2 * k:, None, :] - centre[:, :, None]), axis=2)
        behind = np.nanmin(np.abs(centre[:, :, None] - x_m[:n - 2 * k, None, :]), axis=2)
    out[k:n - k] = (ahead + behind) * rate_hz / (2 * k)
    if median_half_width(rate_hz) == 0:
        return out
    shifted = np.stack([out, np.roll(out, 1, axis=0), np.roll(out, -1, axis=0)])
    shifted[1, 0], shifted[2, -1] = np.nan, np.nan
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns stay NaN
        return np.asarray(np.nanmedian(shifted, axis=0))
