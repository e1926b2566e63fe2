"""Which labelled foot is the stance foot, sample by sample, within one footfall.

The footfall's linking gives a side per sample, but real keypoints break it in places: a label
swapped for a frame or two, both labels put between the feet for a frame. The stance foot's
ankle moves smoothly (a roll of a few cm): a robust quadratic in time through the linked
samples' ankles is its path; each sample takes the label whose ankle lies nearer that path, and
a sample where neither lies within ``_SIGMAS`` robust SDs of it (nor 3 % of the leg) is
dropped: its knee, ankle and foot points become NaN for the fusion to bridge. The path is
fitted without the samples whose two labelled ankles lie within 5 % of the leg of each other:
both labels on one foot (OpenPose's "ghost" leg, MediaPipe's sticky feet) say nothing about
where the other foot is, and 8 such samples of a stance's 18 on the passing swing foot pulled
the quadratic off the planted foot (`ghost_leg` seed 1: a foot angle of −6.8 rad fused over
the hole). A real crossing within 5 % only leaves a sample or two out of the path fit.
"""

from __future__ import annotations

import numpy as np

_SIGMAS = 4.0
_FLOOR_LEGS = 0.03
_ONE_FOOT_LEGS = 0.05
_MAD_TO_SD = 1.4826


def _robust_quadratic(t: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """Fit x(t), y(t) by quadratics, refitted twice without residuals beyond 3 robust SDs."""
    good = np.isfinite(xy).all(axis=1)
    fitted = np.full(xy.shape, np.nan)
    if good.sum() < 4:
        return fitted
    keep = good.copy()
    for _ in range(3):
        coef = [np.polyfit(t[keep], xy[keep, j], 2) for j in range(2)]
        fitted = np.column_stack([np.polyval(c, t) for c in coef])
        r = np.linalg.norm(xy - fitted, axis=1)
        mad = np.median(r[keep]) if keep.any() else 0.0
        keep = good & (r <= 3 * _MAD_TO_SD * mad + 1e-9)
        if keep.sum() < 4:
            break
    return fitted


def reidentify(side: np.ndarray, ankles: np.ndarray, leg_px: float
               ) -> tuple[np.ndarray, np.ndarray]:
    """Return (side, dropped) for one footfall's samples.

    Parameters
    ----------
    side : ndarray of int, shape (m,)
        The linked side per sample (0 = L, 1 = R).
    ankles : ndarray, shape (2, m, 2)
        Both labels' ankles over the footfall, image-up px.
    leg_px : float
        Thigh + shank length (px): the floor of the tolerance is 3 % of it.

    Returns
    -------
    side : ndarray of int, shape (m,)
    dropped : ndarray of bool, shape (m,)
    """
    m = len(side)
    t = np.arange(m, dtype=float)
    one_foot = np.linalg.norm(ankles[0] - ankles[1], axis=-1) < _ONE_FOOT_LEGS * leg_px
    linked = np.where(one_foot[:, None], np.nan, ankles[side, np.arange(m)])
    path = _robust_quadratic(t, linked)
    if not np.isfinite(path).all():
        return side, np.zeros(m, dtype=bool)
    cost = np.linalg.norm(ankles - path[None], axis=-1)  # (2, m)
    cost = np.where(np.isfinite(cost), cost, np.inf)
    best = np.argmin(cost, axis=0)
    low = cost[best, np.arange(m)]
    spread = _MAD_TO_SD * float(np.median(low[np.isfinite(low)])) if np.isfinite(low).any() \
        else 0.0
    dropped = low > max(_SIGMAS * spread, _FLOOR_LEGS * leg_px)
    return best, dropped
