"""What pose estimators do beyond white jitter: errors that persist, points held, doubt, renaming.

- **Correlated error** (`ar1`): a detector's error on a keypoint persists over frames (the
  same blur, the same shoe edge); modelled per keypoint and axis as an AR(1) process whose
  correlation falls to 1/e after ``corr_s`` seconds, its stationary SD the jitter's.
- **Held points** (`hold_lost`): OpenPose's tracking keeps a lost keypoint at its last value
  for a few frames (unlike a dropout, written 0, 0, 0): the coordinates freeze, the
  confidence with them.
- **Far-leg doubt** (`doubt_leg`): a detector unsure of the occluded far leg gives its points a
  low confidence (0.1–0.3) for whole stances while their coordinates stay good.
- **Renamed files** (`lexicographic_names`): a user who exported unpadded names
  (``clip_7_keypoints.json``), sorted them as text (0, 1, 10, 100, …, 11, …) and renumbered
  them 0, 1, 2, …: the file index no longer follows time.
"""

from __future__ import annotations

import numpy as np

_LEG_POINTS = ("Knee", "Ankle", "Heel", "BigToe", "SmallToe")


def ar1(unit: np.ndarray, corr_frames: float) -> np.ndarray:
    """Correlate unit-variance innovations along axis 0: e_t = a e_(t−1) + √(1 − a²) w_t.

    Parameters
    ----------
    unit : ndarray, shape (n, ...)
        Independent innovations of unit variance, frames first.
    corr_frames : float
        Correlation time in frames (a = exp(−1 / corr_frames)); ≤ 0: returned unchanged.

    Returns
    -------
    ndarray, shape (n, ...)
        Unit stationary variance, lag-k correlation a^k.
    """
    if corr_frames <= 0 or len(unit) == 0:
        return unit
    a = float(np.exp(-1.0 / corr_frames))
    out = np.empty_like(unit, dtype=float)
    out[0] = unit[0]
    gain = np.sqrt(1.0 - a * a)
    for i in range(1, len(unit)):
        out[i] = a * out[i - 1] + gain * unit[i]
    return out


def hold_lost(points: np.ndarray, rate: float, frames: tuple[int, int],
              rng: np.random.Generator) -> np.ndarray:
    """Freeze keypoints at their last value for runs of ``frames`` (shortest, longest).

    Parameters
    ----------
    points : ndarray, shape (n, K, 3)
        x_px, y_px, confidence (0 where missing).
    rate : float
        Probability per frame and keypoint that a run starts (the point is lost and held).
    frames : (int, int)
        Run length range in frames, both included.
    rng : numpy Generator

    Returns
    -------
    ndarray, shape (n, K, 3)
        A copy; a run after a missing point is not held (nothing to hold).
    """
    out = points.copy()
    if rate <= 0 or frames[1] < 1:
        return out
    n = len(points)
    for i, k in zip(*np.nonzero(rng.random(points.shape[:2]) < rate), strict=True):
        if i == 0 or out[i - 1, k, 2] <= 0:
            continue
        length = int(rng.integers(frames[0], frames[1] + 1))
        out[i:min(i + length, n), k] = out[i - 1, k]
    return out


def doubt_leg(points: np.ndarray, names: tuple[str, ...], side: str,
              windows: list[tuple[int, int]], *, confidence: tuple[float, float],
              rng: np.random.Generator) -> None:
    """Give one leg's points a low confidence over frame windows, in place.

    Parameters
    ----------
    points : ndarray, shape (n, K, 3)
    names : tuple of str
        The K keypoint names.
    side : str
        ``"L"`` or ``"R"``.
    windows : list of (int, int)
        Frame ranges (first, last, both included): the leg's stances.
    confidence : (float, float)
        The confidence range there; missing points (0) stay missing.
    rng : numpy Generator
    """
    cols = [names.index(side + p) for p in _LEG_POINTS if side + p in names]
    for first, last in windows:
        part = points[max(first, 0):last + 1][:, cols, 2]
        low = rng.uniform(confidence[0], confidence[1], part.shape)
        points[max(first, 0):last + 1, cols, 2] = np.where(part > 0, low, 0.0)


def lexicographic_names(frame: np.ndarray) -> np.ndarray:
    """File index (n,) that each frame gets when unpadded names are sorted as text, renumbered.

    Parameters
    ----------
    frame : ndarray of int, shape (n,)
        The frames' true indices.
    """
    order = sorted(range(len(frame)), key=lambda i: str(int(frame[i])))
    index = np.empty(len(frame), dtype=int)
    index[order] = np.arange(len(frame))
    return index
