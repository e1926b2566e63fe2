"""Which hip is which: the hips' own left/right offset in the image decides (issue 9).

`keypoints.trajectory.relabel` swaps the knee, ankle and foot labels where the footfalls say
the lower legs are swapped, and leaves the hips (estimators swap the lower legs; the hips of a
side view nearly coincide). When the labels were swapped whole (the tracker's or the
estimator's whole-leg swap) the hips are swapped too, and a stance's leg angle is then measured
from the *other* hip. The hips do not coincide in the image: the two hip joints lie about
±(0.09 m + the leg's own offset) to either side of the walking line, and a pinhole camera
magnifies a point at lateral offset Z by 1 + Z / D about its principal point, and a yawed one
also shifts it by Z · sin(yaw) along x. The right-minus-left hip offset d is therefore a
linear function of where the walker is in the image (d ≈ (u − u₀) · 2Z / D + const, u the
hip's column), 5–20 px on the fuzz draws: the other hip leans the leg by d / the leg's image
length, up to 4° (fuzz draw 1047 at the picture's edge).

`hips_swapped` fits that line from the whole walk without trusting any label (the offsets'
second moments, which a swap leaves alone; `hip_offset_fit`), orients it by the near leg (its
shank is the longer, `near_by_shank`) and splits the frames into runs as labelled and swapped
by a two-state Viterbi path (`_two_state_path`), whatever the lower legs do. Where the offset
is within the noise the hips stay as labelled: either choice then leans the leg by less than
the noise. The same offsets place the lateral direction's vanishing point on the horizon
(`depth_vanishing_px`), from which `ground.with_vertical` takes the true vertical.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from keypoints.trajectory.legs import LegPoints

_MIN_FRAMES = 10  # frames with both hips seen, to fit the offset's moments
_T = 3.0  # significance (SDs, SEs) of every decision here; `_T`² the cost of a change of labels
_REJECT = 4.0  # noise SDs off ±the fitted offset: a frame left out of the refit
_MAD_TO_SD = 1.4826


def _moment_fit(d: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Return the coefficients (3, 3): d_x², d_x d_y, d_y² each a quadratic in ``u``."""
    design = np.column_stack([np.ones(len(u)), u, u**2])
    moments = np.column_stack([d[:, 0] ** 2, d[:, 0] * d[:, 1], d[:, 1] ** 2])
    return np.asarray(np.linalg.lstsq(design, moments, rcond=None)[0])


def _sym(row: np.ndarray) -> np.ndarray:
    """Return the symmetric 2 × 2 matrix of (xx, xy, yy)."""
    return np.array([[row[0], row[1]], [row[1], row[2]]])


def _line_from_moments(coef: np.ndarray) -> tuple[np.ndarray, np.ndarray, float] | None:
    """Return (a, b, σ) with E[d dᵀ] = (a + b u)(a + b u)ᵀ + σ² I, up to the sign of (a, b).

    The u² term is b bᵀ (its leading eigenpair gives b), the u term a bᵀ + b aᵀ (solved for
    a), the constant a aᵀ + σ² I (σ² from what a aᵀ leaves on the diagonal). None when the
    offset does not change along the walk (b bᵀ not positive): no line to compare with.
    """
    c0, c1, c2 = (_sym(coef[k]) for k in range(3))
    values, vectors = np.linalg.eigh(c2)
    if values[-1] <= 0:
        return None
    b = np.sqrt(values[-1]) * vectors[:, -1]
    bb = float(b @ b)
    a = c1 @ b / bb - b * float(b @ c1 @ b) / (2 * bb**2)
    noise = float(np.trace(c0 - np.outer(a, a))) / 2
    return a, b, float(np.sqrt(max(noise, 1e-12)))


def hip_offset_fit(d_px: np.ndarray, u_px: np.ndarray, near_right: int = 0
                   ) -> tuple[np.ndarray, float] | None:
    """Return the right − left hip offset predicted at every frame (n, 2) px and its noise SD.

    The labels may be swapped in any frames, so the fit must not depend on them: the second
    moments d dᵀ (the same under a swap) are fitted as quadratics in the column and give the
    line a + b · u up to its sign (`_line_from_moments`). The sign is the camera's: the near
    hip is magnified more, so d's column grows with the column (b_x > 0) when the right leg is
    the near one (``near_right`` +1), shrinks when the left one is (−1); unknown (0), it is
    the sign the labels agree with (Σ d · p > 0). Refitted once without the frames beyond
    `_REJECT` noise SDs from both ±the line (detector outliers).

    Parameters
    ----------
    d_px : ndarray, shape (n, 2)
        Right − left hip offsets as labelled (px; NaN where a hip is unseen).
    u_px : ndarray, shape (n,)
        The hips' mean column (px).
    near_right : int
        +1: the leg labelled right is nearer the camera (`near_by_shank`), −1: the left one,
        0: not known.

    Returns
    -------
    (ndarray (n, 2), float) or None
        None with fewer than `_MIN_FRAMES` frames seen, no spread of the column, an offset
        that does not change along the walk, or a line whose largest offset is below `_T`
        noise SDs (hips that coincide: noise and its tails alone fit lines of about the noise
        SD, and turning such hips round only moves their gaps; fuzz draw 11, legs on the
        line: one stance 7.3° off).
    """
    seen = np.isfinite(d_px).all(axis=1) & np.isfinite(u_px)
    if int(seen.sum()) < _MIN_FRAMES or np.ptp(u_px[seen]) == 0:
        return None
    u = (u_px - np.mean(u_px[seen])) / np.ptp(u_px[seen])
    use = seen
    for _ in range(2):
        line = _line_from_moments(_moment_fit(d_px[use], u[use]))
        if line is None:
            return None
        a, b, sd = line
        predicted = a[None] + u[:, None] * b[None]
        off = np.minimum(np.linalg.norm(d_px - predicted, axis=1),
                         np.linalg.norm(d_px + predicted, axis=1))
        use = seen & (off <= _REJECT * np.sqrt(2.0) * sd)
        if int(use.sum()) < _MIN_FRAMES:
            return None
    if float(np.linalg.norm(predicted[seen], axis=1).max()) < _T * sd:
        return None
    return _oriented(predicted, float(b[0]), d_px[seen], predicted[seen], near_right), sd


def _oriented(predicted: np.ndarray, slope_x: float, d_seen: np.ndarray,
              p_seen: np.ndarray, near_right: int) -> np.ndarray:
    """Return ±``predicted``: the camera's sign if known (`hip_offset_fit`), else the labels'."""
    if near_right and slope_x != 0:
        return predicted * float(np.sign(slope_x)) * near_right
    agree = float(np.sum(np.einsum("nk,nk->n", d_seen, p_seen)))
    return predicted if agree >= 0 else -predicted


def hips_swapped(legs: dict[str, LegPoints], reverse: np.ndarray | None = None) -> np.ndarray:
    """Return per frame whether to exchange the hip labels.

    The right − left hip offset p predicted from the walk (`hip_offset_fit`, oriented by which
    labelled leg is the near one, `near_by_shank`) decides: each frame's evidence for a swap
    is the log-likelihood ratio of its offset about ∓p, and the frames are split into runs as
    labelled and swapped by the path of least cost with a cost of `_T`² per change
    (`_two_state_path`): a run is swapped when its offsets together point against p by more
    than that, and where the offset is within the noise the hips stay as labelled (the lean
    either hip could then cause is within the noise). Turned round, the walker's right hip is
    on the other side of the walking line: the frames of each facing (``reverse``) are fitted
    apart.

    Parameters
    ----------
    legs : dict of str to LegPoints
        ``"L"`` and ``"R"``, the lower legs' labels repaired (`relabel`).
    reverse : ndarray of bool, shape (n,), optional
        Frames walked right → left (`heading.frame_direction` < 0); None: one facing.

    Returns
    -------
    ndarray of bool, shape (n,)
        False where the offset cannot be fitted (too few frames of a facing, a mid-hip
        layout, a walk along which the offset does not change).
    """
    d = legs["R"].hip - legs["L"].hip
    u = 0.5 * (legs["R"].hip[:, 0] + legs["L"].hip[:, 0])
    out = np.zeros(len(d), dtype=bool)
    facing = np.zeros(len(d), dtype=bool) if reverse is None else np.asarray(reverse, dtype=bool)
    for side in (False, True):
        group = facing == side
        fit = hip_offset_fit(np.where(group[:, None], d, np.nan), u, near_by_shank(legs, group))
        if fit is not None:
            gain = np.where(group, 2.0 * np.einsum("nk,nk->n", d, fit[0]) / fit[1] ** 2, 0.0)
            out |= group & _two_state_path(np.nan_to_num(gain), _T**2)
    return out


def near_by_shank(legs: dict[str, LegPoints], frames: np.ndarray) -> int:
    """Return +1 if the leg labelled right is the near one over ``frames``, −1 if the left, or 0.

    The near leg is magnified by about 1 + 2Z / D against the far one (Z its offset from the
    walking line): its shank (knee–ankle, labels repaired by the footfalls and free of the
    hips) is longer in the picture. The median of the right − left shank length decides when
    it is beyond `_T` standard errors (from the MAD, over the frames with both seen); 0
    otherwise. Measured on the fuzz draws: 4.2 % / 5.5 % / 0.5 % / 0.9 % against 2Z / D =
    4.8 % / 5.9 % / 0.5 % / 1.0 % (draws 1007, 1004, 26, 1).
    """
    shank = {k: np.linalg.norm(legs[k].knee[frames] - legs[k].ankle[frames], axis=1)
             for k in ("R", "L")}
    diff = shank["R"] - shank["L"]
    diff = diff[np.isfinite(diff)]
    if len(diff) < _MIN_FRAMES:
        return 0
    median = float(np.median(diff))
    se = _MAD_TO_SD * float(np.median(np.abs(diff - median))) / np.sqrt(len(diff))
    return int(np.sign(median)) if abs(median) > _T * se else 0


def _two_state_path(gain: np.ndarray, switch_cost: float) -> np.ndarray:
    """Return the swapped / as-labelled path that best explains the frames (Viterbi).

    ``gain`` (n,) is each frame's log-likelihood ratio of its labels against the swap
    (2 d · p / σ²: Gaussian offsets about ±p), ``switch_cost`` the cost of a change of state
    (in the same units); the path starts as labelled. A run of m frames inside the walk is
    swapped when its evidence beats two changes, −Σ gain > 2 · switch_cost: with offsets
    ≈ −p, m |p|² / σ² > switch_cost (`_T`² = 9: 9 frames at |p| = σ, 3 at 2σ, 1 at 3σ).
    """
    cost = np.array([0.0, switch_cost])  # as labelled, swapped
    back = np.zeros((len(gain), 2), dtype=bool)  # whether the best way in came from the other
    for t, g in enumerate(gain):
        stay, switch = cost, cost[::-1] + switch_cost
        back[t] = switch < stay
        cost = np.minimum(stay, switch) + np.array([0.0, g])
    state = int(np.argmin(cost))
    path = np.zeros(len(gain), dtype=bool)
    for t in range(len(gain) - 1, -1, -1):
        path[t] = bool(state)
        if back[t, state]:
            state = 1 - state
    return path


def swap_hips(legs: dict[str, LegPoints], swapped: np.ndarray) -> dict[str, LegPoints]:
    """Return the legs with their hips (and hip confidences) exchanged where ``swapped``."""
    left, right = legs["L"], legs["R"]
    m = swapped[:, None]
    conf_l, conf_r = dict(left.confidence), dict(right.confidence)
    if "hip" in conf_l and "hip" in conf_r:
        conf_l["hip"] = np.where(swapped, right.confidence["hip"], left.confidence["hip"])
        conf_r["hip"] = np.where(swapped, left.confidence["hip"], right.confidence["hip"])
    return {"L": replace(left, hip=np.where(m, right.hip, left.hip), confidence=conf_l),
            "R": replace(right, hip=np.where(m, left.hip, right.hip), confidence=conf_r)}


def depth_vanishing_px(legs: dict[str, LegPoints], frames: np.ndarray) -> np.ndarray | None:
    """Return the vanishing point of the lateral direction (2,), image-up px, from the hips.

    The right and left hip joints lie on a line across the walk (world Z); every such line
    passes through Z's vanishing point V, which lies on the horizon, and a hip pair's offset
    is d = λ (V − hip) with λ = ±2Z / D (the near hip magnified more). Fitting d = α + β u
    over ``frames`` (labels repaired, `hips_swapped`) gives λ = −β_x and V = hip + d / λ at
    the frames' mean column (λ changes a little along the walk with the walker's depth).
    Least squares refitted twice without the frames beyond 3 robust SDs; None when β_x is
    within `_T` standard errors of 0 or the fitted offset never exceeds `_T` noise SDs (hips
    that coincide, a walk too short to show the change): V is then not placed.
    """
    right, left = legs["R"].hip[frames], legs["L"].hip[frames]
    d, u = right - left, 0.5 * (right[:, 0] + left[:, 0])
    seen = np.isfinite(d).all(axis=1) & np.isfinite(u)
    if int(seen.sum()) < _MIN_FRAMES or np.ptp(u[seen]) == 0:
        return None
    d, u, hip = d[seen], u[seen], 0.5 * (right + left)[seen]
    design = np.column_stack([np.ones(len(u)), u - u.mean()])
    keep = np.ones(len(u), dtype=bool)
    for _ in range(3):  # least squares, then twice without the frames beyond 3 robust SDs
        coef = np.linalg.lstsq(design[keep], d[keep], rcond=None)[0]
        residual = d - design @ coef
        sd = _MAD_TO_SD * np.median(np.abs(residual[keep]), axis=0)
        keep = (np.abs(residual) <= 3.0 * np.maximum(sd, 1e-9)).all(axis=1)
        if int(keep.sum()) < _MIN_FRAMES:
            return None
    spread = float(np.sqrt(np.sum((u[keep] - u.mean()) ** 2)))
    offset = np.linalg.norm(design @ coef, axis=1)
    if abs(coef[1, 0]) <= _T * sd[0] / spread or offset.max() < _T * float(np.max(sd)):
        return None
    return np.asarray(hip.mean(axis=0) + coef[0] / -coef[1, 0])
