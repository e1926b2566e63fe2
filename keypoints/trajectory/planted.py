"""Stance samples whose foot keypoints are not on the planted foot, dropped before the fusion.

A planted foot rolls without slip: some point of it bears weight at every sample (the heel,
the sole, then the toes sit on the footfall's floor), and its ankle moves forward only, slowly
(|v| ≈ h·ω ≈ 0.1 m × a few rad/s): rolling a convex foot forward about its contact point moves
the ankle, which sits above that point, forward. A swing foot moves at metres per second, its
lowest point 50–150 mm up as it passes. A pose estimator that puts the stance foot's labels on
the passing swing foot (MediaPipe on sports2d_demo4: stance 1's samples 12–16 of 17, the ankle
x going 106, 128, 132, 114, 86, 68 mm; the generator's ``sticky_feet``) breaks both: the
labelled foot is off the ground, then its labels glide back ahead of (or behind) the planted
ankle's path. Such a sample is no observation of the planted foot: all its foot keypoints are
set to NaN, for the rigid fusion to bridge the gap (`keypoints.trajectory.rigid_foot`) instead
of fitting them.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from scipy.optimize import isotonic_regression

from keypoints.trajectory.local_ground import CONTACT_KEYS

FOOT_KEYS = ("ankle", "heel", "big_toe", "small_toe")
_MAD_TO_SD = 1.4826
_SECOND_DIFF_SD = np.sqrt(6.0)  # SD of x[i-1] - 2x[i] + x[i+1] over that of x (white noise)
_MIN_SAMPLES = 5
_L1_PASSES = 8
_L1_FLOOR_M = 1e-4  # IRLS weight floor, 0.1 mm: far below any keypoint noise


def smooth_noise_sd(values: np.ndarray) -> float:
    """Return a robust SD of the white noise on a smooth series (NaN if < 5 finite values).

    The second differences of a smooth path are ≈ 0 while those of white noise have SD √6 σ;
    their MAD ignores the few large ones a run of wrong samples makes at its ends.
    """
    v = values[np.isfinite(values)]
    if v.size < _MIN_SAMPLES:
        return float("nan")
    d2 = v[:-2] - 2.0 * v[1:-1] + v[2:]
    return _MAD_TO_SD * float(np.median(np.abs(d2 - np.median(d2)))) / _SECOND_DIFF_SD


def _spread(values: np.ndarray) -> float:
    """Return the robust SD (1.4826 MAD about the median) of the finite values (NaN if none)."""
    v = values[np.isfinite(values)]
    return _MAD_TO_SD * float(np.median(np.abs(v - np.median(v)))) if v.size else float("nan")


def forward_fit(x: np.ndarray) -> np.ndarray:
    """Return the L1 non-decreasing fit (m,) of a series finite at every sample.

    Iteratively reweighted least squares (weights 1/|residual|) over scipy's isotonic
    regression: a few samples far off the forward path do not drag it, as they drag the
    least-squares one.
    """
    w = np.ones_like(x)
    fit = x
    for _ in range(_L1_PASSES):
        fit = np.asarray(isotonic_regression(x, weights=w).x, dtype=float)
        r = np.abs(x - fit)
        w = 1.0 / np.maximum(r, _L1_FLOOR_M + 1e-3 * r.max())
    return fit


def lowest_height_m(points_m: Mapping[str, np.ndarray], n: int) -> np.ndarray:
    """Return the lowest contact keypoint's height (n,) per sample, NaN where none is seen.

    Without a heel point the ankle counts too, lowered by its height on the flat foot
    (`heelless_ankle_m`): over the heel rocker no toe is on the floor.
    """
    out = np.full(n, np.nan)
    keys = [k for k in CONTACT_KEYS if k in points_m]
    if keys:
        heights = np.stack([np.asarray(points_m[k], dtype=float)[:, 1] for k in keys])
        if "heel" not in keys and "ankle" in points_m:
            heights = np.vstack([heights, heelless_ankle_m(points_m["ankle"][:, 1], heights)])
        seen = np.isfinite(heights).any(axis=0)
        out[seen] = np.nanmin(heights[:, seen], axis=0)
    return out


def heelless_ankle_m(ankle_y_m: np.ndarray, toes_y_m: np.ndarray,
                     contact_height_m: float = 0.02) -> np.ndarray:
    """Return the ankle's height (m,) above its height on the flat foot.

    That height is the lower quartile of the ankle's over the samples with a toe within
    ``contact_height_m`` of the floor (the toe rocker lifts the ankle in the others); the
    ankle unchanged where no toe ever is.

    Parameters
    ----------
    ankle_y_m : ndarray, shape (m,)
    toes_y_m : ndarray, shape (P, m)
        Heights above the floor, NaN where missing.
    contact_height_m : float
    """
    with np.errstate(invalid="ignore"):
        low = np.min(np.where(np.isnan(toes_y_m), np.inf, toes_y_m), axis=0)
        flat = ankle_y_m[(low < contact_height_m) & np.isfinite(ankle_y_m)]
    return ankle_y_m - (float(np.percentile(flat, 25.0)) if flat.size else 0.0)


def _off_ground(low_m: np.ndarray, sigmas: float, floor_m: float) -> np.ndarray:
    """Return the mask of samples whose lowest point is above the floor beyond the noise."""
    sd = smooth_noise_sd(low_m)
    if not np.isfinite(sd):
        return np.zeros(len(low_m), dtype=bool)
    return np.nan_to_num(low_m, nan=0.0) > max(sigmas * sd, floor_m)


def _grow(bad: np.ndarray, off_path: np.ndarray) -> np.ndarray:
    """Return ``bad`` grown, both ways, into the contiguous samples that are ``off_path``."""
    out = bad.copy()
    n = len(out)
    for order, step in ((range(1, n), 1), (range(n - 2, -1, -1), -1)):
        for i in order:
            out[i] |= bool(out[i - step] and off_path[i])
    return out


def unplanted(points_m: Mapping[str, np.ndarray], sigmas: float, floor_m: float) -> np.ndarray:
    """Return the mask (m,) of stance samples whose foot labels are not on the planted foot.

    A sample is off the planted foot when its lowest contact keypoint stands above the
    footfall's floor (y = 0) by more than ``sigmas`` noise SDs (`smooth_noise_sd`) and
    ``floor_m``: the labels sit on the swing foot. The run grows into the samples next to it
    whose departure from the planted samples — the ankle from their forward-only path
    (`forward_fit`), the lowest point from the floor, each in robust SDs of the planted
    samples' own, combined as √(z_x² + z_y²) — exceeds ``sigmas``: the labels gliding to or
    from the swing foot.

    Parameters
    ----------
    points_m : mapping of str to ndarray, shape (m, 2)
        Ground-frame keypoints of one stance (x forward, y up from its floor, m), NaN where
        missing; ``ankle`` required, the contact keys used where present.
    sigmas, floor_m : float
        Noise SDs, and the smallest height (m), beyond which a sample is off.
    """
    ankle = np.asarray(points_m["ankle"], dtype=float)
    low = lowest_height_m(points_m, len(ankle))
    bad = _off_ground(low, sigmas, floor_m)
    seen = np.isfinite(ankle).all(axis=1) & ~bad
    if not bad.any() or seen.sum() < _MIN_SAMPLES:
        return bad
    ahead = _ahead_of_path(points_m, seen)
    z_x = np.nan_to_num(ahead / _spread(ahead[seen]))
    z_y = np.nan_to_num(np.maximum(low, 0.0) / _spread(low[seen]))
    return _grow(bad, np.hypot(z_x, z_y) > sigmas)


def _ahead_of_path(points_m: Mapping[str, np.ndarray], seen: np.ndarray) -> np.ndarray:
    """Return the foot keypoints' mean x departure (m,) from their own forward-only paths.

    Every point of a foot rolling forward without slip moves forward (its velocity ω × (P − C)
    has the x component ω·(y_P − y_C) ≥ 0, the contact C lowest), so each foot keypoint's x
    gets its own `forward_fit` through the ``seen`` samples; labels gliding to or from the
    swing foot move together, and the mean over the keypoints (NaN where none is seen) has
    about half the noise of the ankle's alone.
    """
    n = len(seen)
    rows = []
    for key in FOOT_KEYS:
        if key not in points_m:
            continue
        x = np.asarray(points_m[key], dtype=float)[:, 0]
        ok = seen & np.isfinite(x)
        if ok.sum() >= _MIN_SAMPLES:
            rows.append(x - np.interp(np.arange(n), np.flatnonzero(ok), forward_fit(x[ok])))
    if not rows:
        return np.full(n, np.nan)
    stack = np.stack(rows)
    finite = np.isfinite(stack)
    return np.where(finite.any(axis=0), np.nansum(stack, axis=0) /
                    np.maximum(finite.sum(axis=0), 1), np.nan)


def drop_unplanted(points_m: Mapping[str, np.ndarray], sigmas: float, floor_m: float
                   ) -> tuple[dict[str, np.ndarray], int]:
    """Return the points with every foot keypoint NaN where `unplanted`, and that count.

    The hip and knee are kept: the swing foot takes only the foot's labels.

    Parameters
    ----------
    points_m : mapping of str to ndarray, shape (m, 2)
        Ground-frame keypoints of one stance (m), y up from the footfall's floor.
    sigmas, floor_m : float
        See `unplanted`.
    """
    out = {k: np.asarray(v, dtype=float) for k, v in points_m.items()}
    if "ankle" not in out:
        return out, 0
    bad = unplanted(out, sigmas, floor_m)
    for key in FOOT_KEYS:
        if key in out:
            out[key] = np.where(bad[:, None], np.nan, out[key])
    return out, int(bad.sum())


def heelless_ankle_contact(toes_m: np.ndarray, ankle_m: np.ndarray, contact_height_m: float
                    ) -> np.ndarray:
    """Return the ankle as a contact point (n, 2, 1, 2), lowered by its flat-foot height.

    A heel strike lowers the heel, not the toes, onto the floor; without a heel point the
    ankle shows it: it stops coming down there, at about the height it keeps while the foot
    is flat (as the ankle-only layouts' ground line through still ankles assumes;
    `heelless_ankle_m`, both feet pooled).
    """
    toes = np.moveaxis(toes_m[..., 1], 2, 0).reshape(toes_m.shape[2], -1)  # (P, n·2)
    lowered = heelless_ankle_m(ankle_m[..., 1].ravel(), toes, contact_height_m)
    out = ankle_m.copy()
    out[..., 1] = lowered.reshape(ankle_m.shape[:2])
    return out[:, :, None, :]
