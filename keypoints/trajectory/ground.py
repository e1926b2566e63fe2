"""The ground line and the rotation into the ground frame (DESIGN §2).

Image points are put in an *image-up* pixel frame, X = x_px, Y = −y_px. The ground is a line
Y = a_leg + b·X fitted robustly through weight-bearing contact keypoints; the slope is shared by
both legs, the offset may differ per leg (the feet are at different depths, so a horizontal
camera sees their ground lines at different heights). The offsets are keyed by *depth side*
(`depth_side`): the side leg L is on while walking left → right. After a turn the walker walks
the other way and each leg is on the other side: the near leg is the far one. Rotating by
−atan(b) removes camera roll and floor tilt; each stance is then mirrored by its own walking
direction (`keypoints.trajectory.stance_build`), so x points along its walk.

A wide-angle lens bends the floor line (barrel distortion: k1 ≈ −0.2 lifts the picture's ends
by ~45 px against its middle), and so does a walker curving at a changing depth: the fit then
adds a bend, Y += κ (X − X₀)², kept only where it is both significant (``_BEND_T`` standard
errors) and larger than the contact points' own scatter about the line (``_BEND_SCATTER``):
a straight floor, which a pinhole camera images as a straight line, keeps κ = 0.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from keypoints.errors import NoWalkerError
from keypoints.nanstats import nanmedian

LEGS = ("L", "R")


def depth_side(leg: str, direction: int) -> str:
    """Return the depth side (a `GroundLine.offset_px` key) of ``leg`` walking ``direction``.

    ``leg`` itself walking left → right (+1), the other leg's key walking right → left: turned
    round, the left leg is where the right one was.
    """
    return leg if direction > 0 else LEGS[1 - LEGS.index(leg)]
_MAD_TO_SD = 1.4826
_BEND_T = 5.0
_BEND_SCATTER = 3.0


@dataclass(frozen=True)
class GroundLine:
    """The ground Y = offset_px[leg] + tan(slope_rad) · X in image-up pixels.

    Attributes
    ----------
    slope_rad : float
        Ground angle in the image-up frame (camera roll / floor tilt).
    offset_px : dict of str to float
        Intercept for depth sides ``"L"`` and ``"R"`` (`depth_side`; equal unless fitted per
        leg), image-up px.
    n_points : int
        Contact samples used in the final fit.
    tilt_rad : float
        How far the true vertical leans from the normal of the ground line (see
        `with_vertical`); 0 when the camera looks square-on or is only rolled.
    bend_per_px : float
        κ of the bend Y += κ (X − X₀)² (1/px; 0: a straight line).
    bend_centre_px : float
        X₀ (image-up px).
    """

    slope_rad: float
    offset_px: dict[str, float]
    n_points: int
    tilt_rad: float = 0.0
    bend_per_px: float = 0.0
    bend_centre_px: float = 0.0

    def to_ground(self, xy_fu: np.ndarray, leg: str | None) -> np.ndarray:
        """Rotate image-up px (…, 2) by −slope; y = 0 on the depth side's ground line (px).

        x is then sheared by y · tan(tilt_rad), so a point straight above another has its x.
        ``leg=None`` uses the mean offset (for points of the body's mid-plane).
        """
        c, s = np.cos(self.slope_rad), np.sin(self.slope_rad)
        offset = np.mean(list(self.offset_px.values())) if leg is None else self.offset_px[leg]
        bend = self.bend_per_px * (xy_fu[..., 0] - self.bend_centre_px) ** 2
        x = c * xy_fu[..., 0] + s * xy_fu[..., 1]
        y = -s * xy_fu[..., 0] + c * (xy_fu[..., 1] - bend) - offset * c
        return np.stack([x + y * np.tan(self.tilt_rad), y], axis=-1)


def with_vertical(ground: GroundLine, hip_xy_fu: np.ndarray,
                  depth_vanishing_fu: np.ndarray | None = None) -> GroundLine:
    """Return the ground line with the true vertical taken from the hip's path.

    A camera that is rolled tilts the floor line, the hip's path and every vertical alike. A
    camera yawed to the walk tilts the floor line by perspective alone (a line below the
    camera height climbs toward the horizon as it recedes, by about tan(yaw) × its depth
    below the camera / the distance) while verticals stay vertical: rotating by the floor's
    slope then leans them. A line at the camera's height keeps only the roll; the hip's path,
    about level with a camera held at waist height, is taken as that line (a camera at a
    height H leaves a lean of about (H − hip height) / hip height of the slopes' difference).

    Parameters
    ----------
    ground : GroundLine
    hip_xy_fu : ndarray, shape (m, 2)
        Image-up px of the hip centre while walking (NaN rows ignored).
    depth_vanishing_fu : ndarray, shape (2,), optional
        The vanishing point of the direction across the walk (image-up px; from the two hips,
        `hip_labels.depth_vanishing_px`). It lies on the horizon, and so does the vanishing
        point of the walk, where the floor line and the hip's path meet: the horizon through
        both has the roll's slope whatever the camera height (`horizon_slope`), and is used
        instead of the hip's path when given and the floor line is straight (a bent one,
        `bend_per_px`, has no one slope to meet the hip's path with).
    """
    good = hip_xy_fu[np.isfinite(hip_xy_fu).all(axis=1)]
    if len(good) < 3 or np.ptp(good[:, 0]) == 0:
        return ground
    hip = fit_ground({"L": good}, per_leg=False)
    level = hip.slope_rad
    if depth_vanishing_fu is not None and ground.bend_per_px == 0:
        offset = float(np.mean(list(ground.offset_px.values())))
        level = horizon_slope(ground.slope_rad, offset, hip.slope_rad, hip.offset_px["L"],
                              depth_vanishing_fu)
    return replace(ground, tilt_rad=level - ground.slope_rad)


def horizon_slope(floor_rad: float, floor_px: float, hip_rad: float, hip_px: float,
                  vanishing_px: np.ndarray) -> float:
    """Return the angle (rad) of the horizon through the walk's and a second vanishing point.

    The floor line Y = floor_px + tan(floor_rad) X and the hip's path meet at the walk's
    vanishing point (at infinity when parallel: homogeneous coordinates); ``vanishing_px``
    (2,) is another point of the horizon. All image-up px.
    """
    floor = np.array([np.tan(floor_rad), -1.0, floor_px])
    path = np.array([np.tan(hip_rad), -1.0, hip_px])
    walk = np.cross(floor, path)
    horizon = np.cross(np.array([vanishing_px[0], vanishing_px[1], 1.0]), walk)
    return float(np.arctan(-horizon[0] / horizon[1]))


def fit_ground(samples: dict[str, np.ndarray], per_leg: bool, bend: bool = False
               ) -> GroundLine:
    """Fit the ground line robustly through contact samples.

    Least squares with a shared slope and one intercept per leg (or one in all), then
    refitted without the points farther than 3 robust standard deviations. With ``bend`` a
    shared bend is fitted too, and kept where the module's rule says so.

    Parameters
    ----------
    samples : dict of str to ndarray, shape (m, 2)
        Image-up px of weight-bearing contact keypoints of legs ``"L"`` and ``"R"``.
    per_leg : bool
        One intercept per leg.
    bend : bool
        Try a bend κ (X − X₀)² (X₀ the points' median X).

    Returns
    -------
    GroundLine
    """
    xs, ys, which = [], [], []
    for i, leg in enumerate(LEGS):
        pts = samples.get(leg, np.zeros((0, 2)))
        pts = pts[np.isfinite(pts).all(axis=1)]
        xs.append(pts[:, 0])
        ys.append(pts[:, 1])
        which.append(np.full(len(pts), i if per_leg else 0))
    x, y, w = np.concatenate(xs), np.concatenate(ys), np.concatenate(which)
    if x.size < 3 or np.ptp(x) == 0:
        raise NoWalkerError("no walker that moves: too few still foot points to find the ground "
                            "(a foot at rest is still in the picture of a fixed camera; a "
                            "panning one moves them)")
    centre = float(np.median(x)) if bend else 0.0
    curve = (x - centre) ** 2 if bend and x.size > 5 else None
    coef, keep = _robust_fit(x, y, w, curve)
    if curve is not None and not _bend_kept(x, y, w, curve, coef=coef, keep=keep):
        coef, keep = _robust_fit(x, y, w, None)
    offsets = {leg: float(coef[1 + i]) for i, leg in enumerate(LEGS)}
    return GroundLine(slope_rad=float(np.arctan(coef[0])), offset_px=offsets,
                      n_points=int(keep.sum()), bend_per_px=float(coef[3]),
                      bend_centre_px=centre)


def _robust_fit(x: np.ndarray, y: np.ndarray, which: np.ndarray, curve: np.ndarray | None
                ) -> tuple[np.ndarray, np.ndarray]:
    """Least squares, twice refitted without the points beyond 3 robust SDs; (coef, kept)."""
    keep = np.ones(x.size, dtype=bool)
    for _ in range(2):
        coef, residual = _lstsq_line(x, y, which, keep, curve)
        mad = nanmedian(np.abs(residual[keep]))
        keep = np.abs(residual) <= max(3 * _MAD_TO_SD * mad, 1e-9)
    return coef, keep


def _bend_kept(x: np.ndarray, y: np.ndarray, which: np.ndarray, curve: np.ndarray, *,
               coef: np.ndarray, keep: np.ndarray) -> bool:
    """Whether the fitted bend is significant and sags more than the points scatter.

    Significant: |κ| beyond ``_BEND_T`` standard errors (residual SD from the MAD, the
    design's normal matrix); visible: its sag over the points' X range beyond
    ``_BEND_SCATTER`` residual SDs.
    """
    design = _design(x, which, curve)[keep]
    design = design[:, design.any(axis=0)]
    residual = y[keep] - _design(x, which, curve)[keep] @ coef
    sd = _MAD_TO_SD * float(np.median(np.abs(residual)))
    cov = np.linalg.pinv(design.T @ design)
    se = sd * float(np.sqrt(cov[-1, -1]))
    sag = abs(coef[3]) * (0.5 * np.ptp(x[keep])) ** 2
    return bool(abs(coef[3]) > _BEND_T * se and sag > _BEND_SCATTER * sd)


def _design(x: np.ndarray, which: np.ndarray, curve: np.ndarray | None) -> np.ndarray:
    """Columns slope, intercept 0, intercept 1, bend (zeros without ``curve``)."""
    bend = np.zeros_like(x) if curve is None else curve
    return np.column_stack([x, which == 0, which == 1, bend]).astype(float)


def _lstsq_line(x: np.ndarray, y: np.ndarray, which: np.ndarray, keep: np.ndarray,
                curve: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Return coefficients [slope, intercept_0, intercept_1, bend] and every point's residual."""
    design = _design(x, which, curve)
    used = design[keep].any(axis=0)
    used[0] = True
    coef = np.zeros(4)
    coef[used] = np.linalg.lstsq(design[keep][:, used], y[keep], rcond=None)[0]
    if not used[2]:
        coef[2] = coef[1]
    if not used[1]:
        coef[1] = coef[2]
    return coef, y - design @ coef
