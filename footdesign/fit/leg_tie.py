"""The leg angle as a prior on the joint fit's foot angles (issue 9: a well-posed fixed point).

The ankle path alone fixes a sample's foot angle γ_i only through the rolling rule dx/dγ = h,
and the joint fit's alternation then has a nearly flat direction: every stance's angles
stretched about their middle together (the frozen map contracts by 0.95–0.996 along it), so
its fixed point wanders along that direction with the noise. The data hold more: the measured
leg angle θ_i, which is the foot's angle in the biped (γ = θ, DESIGN §2) up to a constant per
stance (its hip estimate, its events). Each sample is then measured twice,

    p_i = A_s(γ_i) + ε_i,   ε_i ~ N(0, σ² I) (weighted w_i),
    θ_i = γ_i + c_s + η_i,  η_i ~ N(0, σ_η²),

and the re-assignment of the angles minimises, per stance and jointly with its free c_s,

    Σ_i w_i ‖A_s(γ_i) − p_i‖² / σ² + Σ_i (γ_i − θ_i − c_s)² / σ_θ²

(Gauss–Newton from the orthogonal projections, c_s profiled out in closed form). A free c_s
per stance leaves the rotation to the orientation rule and each stance's mean angle to its
path: the tie acts on the shape of γ within the stances, the slow direction's.

σ_θ comes from the data's own residuals (:func:`tie_sd_rad`): against the path's orthogonal
projections γ̂_i, r_i = θ_i − γ̂_i − c_s has variance σ_η² + s_i², s_i = σ / ‖A′(γ̂_i)‖ the
projection's own error along the path (A′ = (h, h′)), so σ_η² is the robust variance of r less
the mean s_i². Leg-angle errors correlated in time (a smoothed hip) inform a slow pattern less
than as many independent ones: σ_θ² = σ_η² (1 + φ) / (1 − φ) with φ the lag-1 autocorrelation of
η (the variance of an AR(1) mean; the white s_i add nothing at lag 1). A leg angle that does not
follow the foot (a human's ankle flexing, no leg angle at all) makes σ_η large and the tie weak.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from footdesign.fit import project, robust
from footdesign.support_table import SupportTable

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

#: Smallest σ_η used (rad, 0.01°): exact leg angles tie the foot angles, never divide by zero.
MIN_SD_RAD = math.radians(0.01)
#: Largest lag-1 autocorrelation used (a 19-fold variance inflation at most).
MAX_LAG_CORRELATION = 0.9
#: Residuals beyond this many robust SDs do not estimate σ_θ (a leg angle's outlier).
TRIM = 3.0
#: Samples of robust weight below this do not estimate σ_θ (their projection is an outlier's).
MIN_WEIGHT = 0.5


def tie_sd_rad(residual_rad: FloatArray, path_sd_rad: FloatArray, stance: IntArray,
               weights: FloatArray) -> float:
    """σ_θ of the tie (rad) from the leg-angle residuals against the path's own angles.

    Parameters
    ----------
    residual_rad : (n,) array
        θ_i − γ̂_i, γ̂ the orthogonal projections (rad); each stance's median is removed here.
    path_sd_rad : (n,) array
        s_i = σ / ‖A′(γ̂_i)‖, the projection's own SD along the path (rad).
    stance : (n,) int array
        Stance of each sample (consecutive samples of one stance are neighbours in time).
    weights : (n,) array
        Robust weights; samples below ``MIN_WEIGHT`` are left out.

    Returns
    -------
    float
        σ_η √((1 + φ) / (1 − φ)), σ_η at least ``MIN_SD_RAD``.

    The variance of r is its mean square over the samples within ``TRIM`` robust SDs (the
    s_i vary along the path, so r is a scale mixture: its MAD would understate the mean
    square that the mean s_i² is subtracted from; on the round trips 0.98° against 1.20°).
    """
    r = np.asarray(residual_rad, dtype=float).copy()
    for s in np.unique(stance):
        mine = stance == s
        r[mine] -= np.median(r[mine])
    good = weights >= MIN_WEIGHT
    good = good if good.sum() >= 4 else np.ones_like(good)
    cut = TRIM * robust.MAD_SCALE * float(np.median(np.abs(r[good])))
    good = good & (np.abs(r) <= cut) if np.sum(good & (np.abs(r) <= cut)) >= 4 else good
    total = float(np.mean(r[good] ** 2))
    var = max(total - float(np.mean(path_sd_rad[good] ** 2)), MIN_SD_RAD**2)
    phi = _lag_correlation(r, stance, good, var)
    return math.sqrt(var * (1.0 + phi) / (1.0 - phi))


def _lag_correlation(r: FloatArray, stance: IntArray, good: NDArray[np.bool_],
                     var: float) -> float:
    """φ = lag-1 autocovariance of r within the stances / σ_η², clipped to [0, 0.9]."""
    pair = (stance[1:] == stance[:-1]) & good[1:] & good[:-1]
    if pair.sum() < 3:
        return 0.0
    # trimmed at 3 robust SDs of r: one outlier's square would dominate the covariance
    cut = 3.0 * robust.MAD_SCALE * float(np.median(np.abs(r[good])))
    keep = pair & (np.abs(r[1:]) <= cut) & (np.abs(r[:-1]) <= cut)
    if keep.sum() < 3:
        return 0.0
    cov = float(np.mean(r[1:][keep] * r[:-1][keep]))
    return min(max(cov / var, 0.0), MAX_LAG_CORRELATION)


def path_sd_rad(table: SupportTable, gamma_rad: FloatArray, scale_m: float) -> FloatArray:
    """s_i = σ / ‖A′(γ_i)‖ (rad), ‖A′‖ = √(h² + h′²) (DESIGN §3), shape (n,)."""
    h, dh, _ = table.support(gamma_rad)
    return np.asarray(scale_m / np.maximum(np.hypot(h, dh), 1e-9))


def tied_angles(table: SupportTable, xy_m: tuple[FloatArray, FloatArray],
                gamma_rad: FloatArray, leg_angle_rad: FloatArray, stance: IntArray, *,
                weights: FloatArray, scale_m: float, sd_rad: float) -> FloatArray:
    """Foot angles minimising the path misfit and the leg-angle tie, per stance (rad, (n,)).

    Gauss–Newton from ``gamma_rad`` (the orthogonal projections): with A linearised at γ_i,
    a_i = w_i ‖A′‖² / σ², g_i = w_i A′·(p_i − A(γ_i)) / σ², b = 1 / σ_θ² and u_i = θ_i − γ_i,
    each sample's step is δ_i = (g_i + b (u_i + c_s)) / (a_i + b), and c_s minimises
    Σ k_i (g_i / a_i − u_i − c_s)², k_i = a_i b / (a_i + b): the two quadratics profiled.

    Parameters
    ----------
    table : SupportTable
        The foot.
    xy_m : ((n,), (n,)) arrays
        The samples less their stance's offsets (m).
    gamma_rad, leg_angle_rad : (n,) arrays
        Starting foot angles and measured leg angles (rad).
    stance : (n,) int array
    weights : (n,) array
        Robust weights of the positions.
    scale_m, sd_rad : float
        σ (m) and σ_θ (rad).

    Returns
    -------
    (n,) array
        Within ±π/2.
    """
    g = np.array(gamma_rad, dtype=float)
    b = 1.0 / sd_rad**2
    for _ in range(project.STEPS):
        x, y, dx, dy = project.model_path(table, 0.0, g)
        a = weights * (dx * dx + dy * dy) / scale_m**2
        grad = weights * ((xy_m[0] - x) * dx + (xy_m[1] - y) * dy) / scale_m**2
        u = leg_angle_rad - g
        k = a * b / (a + b)
        pull = b * grad / (a + b) - k * u  # k (g/a − u), finite where a = 0
        c = np.bincount(stance, pull) / np.maximum(np.bincount(stance, k), 1e-300)
        step = (grad + b * (u + c[stance])) / (a + b)
        step = project.clamp(step, -project.MAX_STEP_RAD, project.MAX_STEP_RAD)
        g = project.clamp(g + step, -0.5 * math.pi, 0.5 * math.pi)
        if np.max(np.abs(step)) < project.SETTLED_RAD:
            break
    return g
