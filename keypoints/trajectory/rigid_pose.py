"""Rigid-body algebra of one foot: rotations, per-frame Procrustes angles, the body-frame shape.

The foot's keypoints (ankle first, then heel and toes) are rigid during stance: in frame t,
keypoint k is at pₖ(t) = a(t) + R(γ(t)) dₖ, with a the ankle, dₖ its constant body-frame offset
(d = 0 for the ankle) and R(γ) the rotation of DESIGN §3, world = (cos γ·x + sin γ·y,
−sin γ·x + cos γ·y): γ > 0 is the foot rolled toward its toe (clockwise, walking to +x).
Arrays: points (n, K, 2) in metres, weights (n, K) (0 where missing).
"""

from __future__ import annotations

import numpy as np

from keypoints.nanstats import nanmedian

HEEL = "heel"
TOES = ("big_toe", "small_toe")


def rotate(offsets: np.ndarray, gamma_rad: np.ndarray) -> np.ndarray:
    """Body-frame offsets (K, 2) → world offsets (n, K, 2) at foot angles γ (n,)."""
    s, c = np.sin(gamma_rad)[:, None], np.cos(gamma_rad)[:, None]
    x, y = offsets[None, :, 0], offsets[None, :, 1]
    return np.stack([c * x + s * y, -s * x + c * y], axis=-1)


def unrotate(world: np.ndarray, gamma_rad: np.ndarray) -> np.ndarray:
    """World offsets (n, K, 2) → body-frame offsets (n, K, 2): the inverse of `rotate`."""
    s, c = np.sin(gamma_rad)[:, None], np.cos(gamma_rad)[:, None]
    x, y = world[..., 0], world[..., 1]
    return np.stack([c * x - s * y, s * x + c * y], axis=-1)


def frame_angles(points: np.ndarray, weights: np.ndarray, shape: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Weighted 2-D Procrustes angle of every frame, given the body-frame shape.

    Parameters
    ----------
    points : ndarray, shape (n, K, 2)
    weights : ndarray, shape (n, K)
        0 where a keypoint is missing.
    shape : ndarray, shape (K, 2)
        Body-frame offsets (ankle first, at the origin).

    Returns
    -------
    gamma_rad : ndarray, shape (n,)
        NaN where fewer than two keypoints are seen.
    inertia_m2 : ndarray, shape (n,)
        Σ w |d − d̄|²: the angle's variance is σ² / inertia for keypoint noise σ.
    """
    p = np.where(weights[..., None] > 0, points, 0.0)
    total = weights.sum(axis=1)
    safe = np.maximum(total, 1e-300)[:, None]
    cp = (weights[..., None] * p).sum(axis=1) / safe
    cd = (weights[..., None] * shape[None]).sum(axis=1) / safe
    pc, dc = p - cp[:, None], shape[None] - cd[:, None]
    cross = (weights * (dc[..., 0] * pc[..., 1] - dc[..., 1] * pc[..., 0])).sum(axis=1)
    dot = (weights * (dc * pc).sum(axis=-1)).sum(axis=1)
    inertia = (weights * (dc**2).sum(axis=-1)).sum(axis=1)
    seen = (weights > 0).sum(axis=1) >= 2
    gamma = np.where(seen, -np.arctan2(cross, dot), np.nan)
    return gamma, np.where(seen, inertia, 0.0)


def frame_residuals(points: np.ndarray, seen: np.ndarray, shape: np.ndarray
                    ) -> tuple[np.ndarray, int]:
    """Residuals of each frame's own rigid pose: the shape fitted to that frame alone.

    Every frame with at least two keypoints gets its own Procrustes angle and translation
    (3 parameters), nothing shared in time, so the residuals hold the keypoint noise whatever
    its correlation over frames (the noise is independent across keypoints, the motion is
    common to them).

    Parameters
    ----------
    points : ndarray, shape (n, K, 2)
    seen : ndarray of bool, shape (n, K)
    shape : ndarray, shape (K, 2)
        Body-frame offsets (ankle first, at the origin).

    Returns
    -------
    residuals : ndarray, shape (m,)
        The residual coordinates (m) of the frames with two or more keypoints.
    dof : int
        The parameters they cost: 3 per such frame.
    """
    w = seen.astype(float)
    gamma, _ = frame_angles(points, w, shape)
    ok = np.isfinite(gamma)
    if not ok.any():
        return np.zeros(0), 0
    p, w, g = points[ok], w[ok], gamma[ok]
    total = w.sum(axis=1)[:, None]
    cp = (w[..., None] * np.where(w[..., None] > 0, p, 0.0)).sum(axis=1) / total
    cd = (w[..., None] * shape[None]).sum(axis=1) / total
    sg, cg = np.sin(g), np.cos(g)
    turned_cd = np.stack([cg * cd[:, 0] + sg * cd[:, 1], -sg * cd[:, 0] + cg * cd[:, 1]], axis=-1)
    resid = p - cp[:, None] - rotate(shape, g) + turned_cd[:, None]
    return resid[w > 0].ravel(), 3 * int(ok.sum())


def initial_angles(points: np.ndarray, weights: np.ndarray, names: tuple[str, ...]
                   ) -> np.ndarray:
    """Foot angle per frame without a shape: the heel → toes line (else ankle → a foot point).

    γ = −(direction of that line), so the first shape has it along +x. NaN where unseen.
    """
    seen = weights > 0
    pts = np.where(seen[..., None], points, np.nan)
    toes = [names.index(n) for n in TOES if n in names]
    if HEEL in names and toes:
        start = pts[:, names.index(HEEL)]
        end = mean_points(pts[:, toes])
    else:
        start, end = pts[:, 0], pts[:, 1]
    vec = end - start
    return -np.arctan2(vec[:, 1], vec[:, 0])


def mean_points(points: np.ndarray) -> np.ndarray:
    """Mean of the seen points along axis 1 of (n, P, 2) (NaN where none is seen)."""
    seen = np.isfinite(points).all(axis=-1)
    total = seen.sum(axis=1)
    summed = np.where(seen[..., None], points, 0.0).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total[:, None] > 0, summed / total[:, None], np.nan)


def body_offsets(points: np.ndarray, ankle_m: np.ndarray, gamma_rad: np.ndarray) -> np.ndarray:
    """Per-frame body-frame offsets (n, K, 2) of the keypoints from the ankle estimate."""
    return unrotate(points - ankle_m[:, None, :], gamma_rad)


def median_shape(points: np.ndarray, weights: np.ndarray, ankle_m: np.ndarray,
                 gamma_rad: np.ndarray) -> np.ndarray:
    """Body-frame shape (K, 2): per-coordinate medians of the seen offsets (ankle at 0)."""
    offsets = body_offsets(points, ankle_m, gamma_rad)
    offsets = np.where((weights > 0)[..., None], offsets, np.nan)
    shape = np.asarray(nanmedian(offsets, axis=0), dtype=float)
    shape[0] = 0.0
    return np.where(np.isfinite(shape), shape, 0.0)


def mean_shape(points: np.ndarray, weights: np.ndarray, ankle_m: np.ndarray,
               gamma_rad: np.ndarray) -> np.ndarray:
    """Body-frame shape (K, 2): weighted means of the offsets (the least-squares shape)."""
    offsets = np.nan_to_num(body_offsets(points, ankle_m, gamma_rad))
    total = np.maximum(weights.sum(axis=0), 1e-300)[:, None]
    shape = (weights[..., None] * offsets).sum(axis=0) / total
    shape[0] = 0.0
    return np.asarray(shape)


def level_gauge(shape: np.ndarray, names: tuple[str, ...]) -> float | None:
    """Angle δ that turns the shape's heel → big toe line horizontal (None without both).

    With ``R(δ)`` applied to the shape and δ subtracted from γ, the foot angle is 0 when the
    heel and big-toe keypoints are level (the small toe when the big toe is missing). The
    small toe lies ~4 cm lateral of the leg: a camera above the floor sees it raised on the far
    foot and lowered on the near one, which would tilt the two feet's gauges apart.
    """
    toes = [names.index(n) for n in TOES if n in names][:1]
    if HEEL not in names or not toes:
        return None
    vec = shape[toes].mean(axis=0) - shape[names.index(HEEL)]
    return float(np.arctan2(vec[1], vec[0]))
