"""Checking a measured ankle path, its noise level, and the exact inverse (DESIGN §3).

A rigid convex foot rolling without slip moves its ankle by dx = h dγ, dy = h′ dγ (Eqs. 10–12),
with h = y > 0 the ankle height. So along a rolling-consistent path the foot angle follows from
the path alone, up to a constant (the rotation the path cannot see):

    γ_i − γ_0 = ∫ dx / y,                                                    (exact inverse)

and the contact is the point where the ankle's velocity is perpendicular to the contact–ankle
line. These give the initial foot angles of the fit; the least squares then recover the contact
points (the foot) from them.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import isotonic_regression

from footdesign.errors import TrajectoryError
from footdesign.fit.params import AnklePath, FitParams

FloatArray = NDArray[np.float64]

def path_arrays(path: AnklePath, params: FitParams) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Read and check ``x_m, y_m, leg_angle_rad`` of a path (raises :class:`TrajectoryError`).

    Parameters
    ----------
    path : AnklePath
        The measured stance.
    params : FitParams
        For ``min_samples`` and whether the leg angle is needed.

    Returns
    -------
    x_m, y_m, leg_angle_rad : (n,) arrays
        Copies as float64 (the leg angle may hold NaN when the orientation does not use it).
    """
    try:
        arrays = [np.asarray(getattr(path, name), dtype=float)
                  for name in ("x_m", "y_m", "leg_angle_rad")]
    except (AttributeError, TypeError, ValueError) as e:
        msg = f"ankle path: need numeric arrays x_m, y_m, leg_angle_rad ({e})"
        raise TrajectoryError(msg) from e
    x, y, leg = (a.ravel() for a in arrays)
    if not x.shape == y.shape == leg.shape or any(a.ndim != 1 for a in arrays if a.size > 1):
        raise TrajectoryError("ankle path: x_m, y_m and leg_angle_rad must be 1-D of one length")
    if x.size < params.min_samples:
        raise TrajectoryError(f"ankle path: {x.size} samples, at least {params.min_samples} needed")
    _check_finite(x, y, leg, params.orientation == "leg_angle")
    below = np.flatnonzero(y <= 0.0)
    if below.size:
        i = int(below[0])
        raise TrajectoryError(f"ankle path: sample {i} has height y = {y[i] * 1e3:.2f} mm ≤ 0; "
                              "a rigid foot keeps the ankle above the ground")
    return x, y, leg


def checked_range(gamma_rad: FloatArray) -> FloatArray:
    """Return the angles, or raise :class:`TrajectoryError` beyond ±90° (no table holds them)."""
    lo, hi = float(gamma_rad.min()), float(gamma_rad.max())
    if lo < -0.5 * math.pi - 1e-9 or hi > 0.5 * math.pi + 1e-9:
        raise TrajectoryError(
            f"ankle path: needs foot angles {math.degrees(lo):.1f}°..{math.degrees(hi):.1f}°, "
            "beyond the ±90° a foot can roll through"
        )
    return gamma_rad


def _check_finite(x: FloatArray, y: FloatArray, leg: FloatArray, need_leg: bool) -> None:
    """Raise :class:`TrajectoryError` naming the first non-finite sample."""
    for name, arr in (("x_m", x), ("y_m", y)) + ((("leg_angle_rad", leg),) if need_leg else ()):
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            raise TrajectoryError(f"ankle path: {name}[{int(bad[0])}] is not finite")


def noise_sd_m(x_m: FloatArray, y_m: FloatArray) -> float:
    """Estimate the measurement noise SD per coordinate from the data alone (m).

    Second-difference pseudo-residuals e_i = (p_{i−1} − 2 p_i + p_{i+1}) / √6 have variance σ²
    for white noise on a path whose curvature is negligible over two samples (Gasser, Sroka and
    Jennen-Steinmetz 1986, Biometrika 73: 625); σ̂² is their mean square, pooled over x and y.
    (The mean square rather than a median: a mean path resampled by linear interpolation has
    exactly zero pseudo-residuals on most of its pieces, and a median would report no noise.)

    Parameters
    ----------
    x_m, y_m : (n,) arrays
        The path (m), n ≥ 3.

    Returns
    -------
    float
        σ̂ (m).
    """
    e = np.concatenate([np.diff(x_m, 2), np.diff(y_m, 2)]) / math.sqrt(6.0)
    return float(np.sqrt(np.mean(e**2)))


def check_forward(x_m: FloatArray, sigma_m: float, params: FitParams) -> None:
    """Raise :class:`TrajectoryError` if the ankle moves backwards by more than the noise allows.

    A rigid foot moves its ankle forward as it rolls (dx/dγ = h = y > 0), so x can only fall
    behind its running maximum by measurement noise: more than ``backward_tolerance_sigma`` σ̂
    is not a rigid foot.
    """
    tol = params.backward_tolerance_sigma * sigma_m
    if x_m[-1] - x_m[0] <= tol:
        raise TrajectoryError(
            f"ankle path: the ankle does not move forward (Δx = {(x_m[-1] - x_m[0]) * 1e3:.2f} mm)"
        )
    check_backward(x_m, sigma_m, params)


def check_backward(x_m: FloatArray, sigma_m: float, params: FitParams) -> None:
    """Raise :class:`TrajectoryError` if x falls behind its running maximum beyond the noise."""
    tol = params.backward_tolerance_sigma * sigma_m
    drop = np.maximum.accumulate(x_m) - x_m
    i = int(np.argmax(drop))
    if drop[i] > tol:
        raise TrajectoryError(
            f"ankle path: the ankle moves backwards by {drop[i] * 1e3:.2f} mm at sample {i} "
            f"(noise {sigma_m * 1e3:.2f} mm); no rigid foot rolling forward does that"
        )


def rollable_run(x_m: FloatArray, sigma_m: float, params: FitParams) -> slice:
    """Return the longest run of samples that never falls behind its running maximum.

    The part of a stance a rigid foot can roll (:func:`check_backward` passes on it): a
    stance whose labels jump to the other foot for a few frames moves its ankle back far
    beyond the noise there, and only the samples on one side of the jump are the stance
    foot's. Ties go to the earliest run.

    Parameters
    ----------
    x_m : (n,) array
        The ankle's x (m), e.g. its running median.
    sigma_m : float
        The path's noise SD (m); the tolerance is ``backward_tolerance_sigma`` of it.
    params : FitParams

    Returns
    -------
    slice
        ``x_m[run]`` is the longest consistent run (all of it when nothing falls back).
    """
    tol = params.backward_tolerance_sigma * sigma_m
    best = (0, 0)
    for i in range(x_m.size):
        top, j = x_m[i], i
        while j < x_m.size and top - x_m[j] <= tol:
            top, j = max(top, x_m[j]), j + 1
        if j - i > best[1] - best[0]:
            best = (i, j)
    return slice(*best)


def relative_angles(x_m: FloatArray, y_m: FloatArray) -> FloatArray:
    """Foot angles from the exact inverse, γ_i − γ_0 = ∫ dx / y (rad), made non-decreasing.

    Parameters
    ----------
    x_m, y_m : (n,) arrays
        The path (m), y > 0.

    Returns
    -------
    (n,) array
        Foot angle of each sample relative to the first (rad). Noise can make the cumulative
        sum dip; the isotonic (least-squares monotone) fit removes that, since a foot rolling
        forward only turns one way.
    """
    dgamma = np.diff(x_m) / (0.5 * (y_m[1:] + y_m[:-1]))
    gamma = np.concatenate([[0.0], np.cumsum(dgamma)])
    return np.asarray(isotonic_regression(gamma).x, dtype=float)


def contact_from_velocity(gamma_rad: FloatArray, y_m: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Contact points in CS-2 from the exact inverse: C = h u + h′ u′ with h = y, h′ = dy/dγ.

    The ankle velocity (h, h′) dγ is perpendicular to the contact–ankle line (Eq. 7), which
    fixes the contact once γ is known. Used to report where the data are rolling-consistent.

    Parameters
    ----------
    gamma_rad : (n,) array
        Foot angles (rad), strictly increasing.
    y_m : (n,) array
        Ankle heights (m).

    Returns
    -------
    x_m, y_m : (n,) arrays
        The contact point of each sample in CS-2 (m).
    """
    dh = np.gradient(y_m, gamma_rad)
    s, c = np.sin(gamma_rad), np.cos(gamma_rad)
    return y_m * s + dh * c, -y_m * c + dh * s
