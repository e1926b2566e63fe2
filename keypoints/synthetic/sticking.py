"""Stance-foot keypoints that stick to the passing swing foot, as MediaPipe's do.

On the shared real clip (sports2d_demo4, frames 78–86) the pose estimator puts both feet's
labels on the swing foot as it passes the planted one: while the swing foot is within ~0.2 m
along the walk the planted foot is not seen at all (both labelled ankles within 6 px of each
other, the "stance" heel 50–120 mm up), then its labels glide back to it over ~3 frames. Here,
at every crossing of the ankles, the stance foot's ankle, heel and toes are replaced by the
swing foot's while the two ankles are within ``within_m`` of each other along the walk, then
blended back to their own positions over the next ``glide`` frames.
"""

from __future__ import annotations

import numpy as np

_FOOT = ("Ankle", "Heel", "BigToe", "SmallToe")


def crossings(x_right_m: np.ndarray, x_left_m: np.ndarray) -> np.ndarray:
    """Return the frames (k,) where the ankles' order along the walk changes (the crossings)."""
    d = np.sign(x_right_m - x_left_m)
    return np.flatnonzero((d[1:] * d[:-1]) < 0) + 1


def _run(apart_m: np.ndarray, c: int, within_m: float) -> tuple[int, int]:
    """Return the frames [first, stop) around crossing ``c`` with the ankles within range."""
    first, stop = c, c
    while first > 0 and apart_m[first - 1] < within_m:
        first -= 1
    while stop < len(apart_m) and apart_m[stop] < within_m:
        stop += 1
    return first, stop


def stick_to_swing(points_px: np.ndarray, names: tuple[str, ...], world: dict[str, np.ndarray],
                   within_m: float, glide: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """Put the stance foot's labels on the swing foot while it passes.

    Parameters
    ----------
    points_px : ndarray, shape (n, K, 2)
        Clean image points of keypoints ``names``.
    names : tuple of str
    world : dict of str to ndarray, shape (n, 3)
        The walker's 3-D keypoints (Y up): the stance foot is the one with the lower ankle.
    within_m : float
        The labels stick while the ankles are this close along the walk (0: never).
    glide : int
        Frames over which they then blend back.

    Returns
    -------
    points_px : ndarray, shape (n, K, 2)
    stuck : ndarray of bool, shape (n,)
        The frames whose stance foot is not where its labels say (stuck or gliding).
    """
    out = points_px.copy()
    n = len(points_px)
    stuck = np.zeros(n, dtype=bool)
    if within_m <= 0:
        return out, stuck
    right, left = world["RAnkle"], world["LAnkle"]
    apart = np.abs(right[:, 0] - left[:, 0])
    for c in crossings(right[:, 0], left[:, 0]):
        stance, swing = ("R", "L") if right[c, 1] < left[c, 1] else ("L", "R")
        first, stop = _run(apart, c, within_m)
        for f in range(first, min(stop + glide, n)):
            w = 1.0 if f < stop else 1.0 - (f - stop + 1) / (glide + 1)
            for part in _FOOT:
                if stance + part in names and swing + part in names:
                    i, j = names.index(stance + part), names.index(swing + part)
                    out[f, i] = (1 - w) * points_px[f, i] + w * points_px[stop - 1, j] \
                        if f >= stop else points_px[f, j]
            stuck[f] = True
    return out, stuck


_GHOST = ("Knee", "Ankle", "Heel", "BigToe", "SmallToe")


def ghost_far_leg(points_px: np.ndarray, names: tuple[str, ...], world: dict[str, np.ndarray],
                  frames: tuple[int, int], rng: np.random.Generator
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Snap the far leg's labels onto the near leg where the legs cross (OpenPose's "ghost").

    In a side view the far leg is hidden behind the near one around each crossing of the
    ankles (one leg in mid-stance, the other in mid-swing); the pose estimator then puts the
    far leg's knee, ankle, heel and toes on the near leg, for a run of ``frames`` (lo, hi)
    frames (uniform, centred on the crossing), and snaps back without a glide.

    Parameters
    ----------
    points_px : ndarray, shape (n, K, 2)
        Clean image points of keypoints ``names``.
    names : tuple of str
    world : dict of str to ndarray, shape (n, 3)
        The walker's 3-D keypoints (Z toward the camera: the near leg has the larger Z).
    frames : (int, int)
        Shortest and longest run (frames); (0, 0): never.
    rng : numpy Generator

    Returns
    -------
    points_px : ndarray, shape (n, K, 2)
    ghost : ndarray of bool, shape (n,)
        The frames whose far-leg labels lie on the near leg.
    """
    out = points_px.copy()
    ghost = np.zeros(len(points_px), dtype=bool)
    if max(frames) <= 0:
        return out, ghost
    for c in crossings(world["RAnkle"][:, 0], world["LAnkle"][:, 0]):
        near, far = ("R", "L") if world["RAnkle"][c, 2] > world["LAnkle"][c, 2] else ("L", "R")
        length = int(rng.integers(frames[0], frames[1] + 1))
        first = max(c - length // 2, 0)
        run = slice(first, min(first + length, len(out)))
        for part in _GHOST:
            if near + part in names and far + part in names:
                out[run, names.index(far + part)] = points_px[run, names.index(near + part)]
        ghost[run] = True
    return out, ghost
