"""How a real recording departs from a still, ideal camera: shake, blurred feet, the border.

- **Camera shake**: a hand-held or tripod-on-a-soft-floor camera moves the whole picture, all
  keypoints of every person together: a per-frame jitter (Gaussian, ``shake_px`` SD per axis)
  plus a slow drift (a sum of three sinusoids of periods 4–13 s with random phases, peak
  ``drift_px``).
- **Blurred feet**: OpenPose gives the heel and toe points of a moving, blurred foot a low
  confidence (0.1–0.4) with a larger error; the noise factor is the spec's
  ``foot_noise_factor``, the confidence range ``foot_confidence``.
- **The border**: with the picture clipping keypoints, a stance whose leg is cut by the image
  border is no complete stance of the truth (the analysis cannot see it all).
"""

from __future__ import annotations

import numpy as np

from keypoints.synthetic.corruption import FOOT_POINTS
from keypoints.synthetic.truth import StanceTruth

_DRIFT_PERIODS_S = (4.0, 7.0, 13.0)
_LEG_PARTS = ("Hip", "Knee", "Ankle", "Heel", "BigToe", "SmallToe")


def shake_offsets_px(n: int, fps: float, shake_px: float, drift_px: float,
                     rng: np.random.Generator) -> np.ndarray:
    """Global image offsets (n, 2) in px: per-frame jitter plus a slow drift.

    Parameters
    ----------
    n : int
        Frames.
    fps : float
        Frame rate (Hz): the drift's periods are in seconds.
    shake_px : float
        SD of the per-frame jitter of each image axis.
    drift_px : float
        Peak of the slow drift along each axis (the sum of its sinusoids, weights 1/3 each).
    rng : numpy Generator
    """
    t = np.arange(n) / fps
    jitter = rng.normal(0.0, shake_px, (n, 2))
    phases = rng.uniform(0.0, 2 * np.pi, (len(_DRIFT_PERIODS_S), 2))
    drift = sum(np.sin(2 * np.pi * t[:, None] / period + phases[i])
                for i, period in enumerate(_DRIFT_PERIODS_S))
    return np.asarray(jitter + drift_px / len(_DRIFT_PERIODS_S) * drift)


def blur_foot_confidence(points: np.ndarray, names: tuple[str, ...],
                         confidence: tuple[float, float], rng: np.random.Generator) -> None:
    """Give the detected heel and toe points (n, K, 3) a confidence in ``confidence``, in place.

    Missing points (confidence 0) stay missing.
    """
    cols = [names.index(p) for p in FOOT_POINTS if p in names]
    conf = points[:, cols, 2]
    low = rng.uniform(confidence[0], confidence[1], conf.shape)
    points[:, cols, 2] = np.where(conf > 0, low, 0.0)


def in_picture(events: list[StanceTruth], inside: np.ndarray, names: tuple[str, ...],
               margin_frames: int) -> list[StanceTruth]:
    """Keep the stances whose leg is in the picture, both events seen.

    The leg (hip → toes) from heel strike to toe-off, the foot (ankle, heel, toes) also
    ``margin_frames`` before and after.

    Parameters
    ----------
    events : list of StanceTruth
    inside : ndarray of bool, shape (n, K)
        Whether each walker keypoint (noise-free) lies inside the picture.
    names : tuple of str
        The K keypoint names.
    margin_frames : int
        Frames before the heel strike and after the toe-off that must be seen too.
    """
    out = []
    for e in events:
        leg = [names.index(e.leg + p) for p in _LEG_PARTS if e.leg + p in names]
        foot = [names.index(e.leg + p) for p in _LEG_PARTS[2:] if e.leg + p in names]
        a = max(e.heel_strike_frame - margin_frames, 0)
        if inside[e.heel_strike_frame:e.toe_off_frame + 1][:, leg].all() and \
                inside[a:e.toe_off_frame + margin_frames + 1][:, foot].all():
            out.append(e)
    return out


def events_seen(events: list[StanceTruth], seen: np.ndarray, names: tuple[str, ...],
                margin_frames: int, absent: tuple[str, ...] = ()) -> list[StanceTruth]:
    """Keep the stances whose feet are seen around both events.

    Each foot (its ankle and one of heel, toes; the ``absent`` ones not asked for) in every
    frame within ``margin_frames`` of the heel strike and of the toe-off: a stance whose heel
    strike falls in a run of absent files or behind a passer cannot be timed, and telling a
    foot in the air from one on the floor needs the other foot too (the analysis asks the
    same: `keypoints.trajectory.footfalls`). A stance seen at its
    events but hidden in between is complete (its path has a hole).

    Parameters
    ----------
    events : list of StanceTruth
    seen : ndarray of bool, shape (n, K)
        Whether each walker keypoint is seen (written and not hidden) in each video frame.
    names : tuple of str
        The K keypoint names.
    margin_frames : int
    absent : tuple of str
        Points the pose estimator never gives (``"SmallToe"``), not asked for.
    """
    feet = [[names.index(side + p) for p in _LEG_PARTS[3:]
             if side + p in names and p not in absent] for side in "LR"]
    ankles = [names.index(side + "Ankle") for side in "LR"]
    contact = [seen[:, f].any(axis=1) if f else np.ones(len(seen), dtype=bool) for f in feet]
    both = np.asarray(seen[:, ankles].all(axis=1) & np.stack(contact, axis=1).all(axis=1))
    out = []
    for e in events:
        around = [f for event in (e.heel_strike_frame, e.toe_off_frame)
                  for f in range(event - margin_frames, event + margin_frames + 1)
                  if 0 <= f < len(seen)]
        if both[around].all():
            out.append(e)
    return out


def finish_points(points: np.ndarray, names: tuple[str, ...], absent: tuple[str, ...],
                  quantise_px: float) -> None:
    """Zero the ``absent`` keypoints and round the others to a ``quantise_px`` grid, in place.

    Parameters
    ----------
    points : ndarray, shape (n, K, 3)
        x_px, y_px, confidence; ``0, 0, 0`` where missing (kept so).
    names : tuple of str
        The K keypoint names.
    absent : tuple of str
        Keypoints without the side letter (``"SmallToe"``) the pose estimator does not give.
    quantise_px : float
        Grid step (px); 0: not rounded.
    """
    cols = [i for i, name in enumerate(names) if name.lstrip("LR") in absent or name in absent]
    points[:, cols] = 0.0
    if quantise_px > 0:
        present = points[..., 2] > 0
        rounded = np.round(points[..., :2] / quantise_px) * quantise_px
        points[..., :2] = np.where(present[..., None], rounded, points[..., :2])
