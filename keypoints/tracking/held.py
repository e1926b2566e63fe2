"""Keypoints held at their last value: OpenPose's tracking keeps a lost point for a few frames.

Unlike a dropout (written 0, 0, 0) a held point is written as if seen: both coordinates repeat
the previous frame's exactly. A detected point never does: its error moves it by a fraction
of a pixel, written to 0.001 px, so an exact repeat of both coordinates has a chance of order
(0.001 px / σ)² per frame. A held toe on the floor after its toe-off kept the foot planted
2–3 frames too long (stress case `held_points`: toe-offs 3 frames late, feet 333–406 mm for
the true 260 mm). The repeats are removed (NaN: the gap filling bridges a short hold). Not
on a pixel grid: a still foot's coordinates rounded to whole pixels (a 480p video, stress
case `low_res`) repeat exactly while seen, so a column on a grid (`on_grid`) keeps them.
"""

from __future__ import annotations

import numpy as np

from keypoints.tracking.filtering import grid_step, true_runs

_GRID_TOLERANCE = 0.01  # a value within 1 % of a grid step of a multiple lies on the grid


def on_grid(values: np.ndarray) -> np.ndarray:
    """Return per column (m,) whether the finite values lie on a grid (`filtering.grid_step`).

    Continuous values have fractional parts (in grid steps) spread over [0, 1): their median
    distance to the nearest multiple is ~0.25; values on the grid have 0.

    Parameters
    ----------
    values : ndarray, shape (n, m)
        NaN where missing.
    """
    step = grid_step(values)
    out = np.zeros(values.shape[1], dtype=bool)
    for j in np.flatnonzero(step > 0):
        col = values[:, j][np.isfinite(values[:, j])] / step[j]
        out[j] = bool(np.median(np.abs(col - np.round(col))) < _GRID_TOLERANCE)
    return out


def held_points(xy: np.ndarray) -> np.ndarray:
    """Return where a keypoint repeats its previous frame exactly (n, K), off a pixel grid.

    Parameters
    ----------
    xy : ndarray, shape (n, K, 2)
        One person's keypoints on its frame grid (px), NaN where missing.

    Returns
    -------
    ndarray of bool, shape (n, K)
        True at every copy of a held run (its first, real value kept); False in the columns
        whose x or y lies on a grid.
    """
    n, k, _ = xy.shape
    last = xy.copy()  # the last seen value of each point, carried over missing frames
    for i in range(1, n):
        gone = ~np.isfinite(last[i]).all(axis=-1)
        last[i, gone] = last[i - 1, gone]
    held = np.zeros((n, k), dtype=bool)
    held[1:] = (xy[1:] == last[:-1]).all(axis=-1)
    grid = np.asarray(on_grid(xy.reshape(n, 2 * k)).reshape(k, 2).any(axis=1))
    return np.asarray(held & ~grid[None, :])


def gaps_holding(missing: np.ndarray, held: np.ndarray) -> np.ndarray:
    """Return the runs of ``missing`` (n, m) that contain a held sample, column by column.

    A held run next to a sample the outlier filter removed is one gap: bridged whole or not.

    Parameters
    ----------
    missing, held : ndarray of bool, shape (n, m)
    """
    out = np.zeros_like(missing)
    for j in np.flatnonzero((missing & held).any(axis=0)):
        for a, b in true_runs(missing[:, j]):
            out[a:b, j] = held[a:b, j].any()
    return out
