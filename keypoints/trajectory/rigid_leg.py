"""One leg's stances fused together: one foot, one rolling function, a pose per stance.

Every stance of a leg is the same rigid foot rolling on the ground, so the stances share its
body-frame shape and its rolling function h(γ) (`keypoints.trajectory.rigid_rolling`); each
stance keeps its own foot-angle trajectory, start x₀ and rolling-line height y_g. The steps:

1. a free rigid fit per stance (`keypoints.trajectory.rigid_free`);
2. the stances' foot-angle gauges aligned (the rotation that best maps each stance's shape
   onto the reference stance's, about the ankle);
3. the joint rolling fit, started from the free fits (with ``keypoint_noise_weights``, each
   keypoint weighted by its own noise in the free fits: `keypoint_precision`);
4. the check: the rolling foot is kept unless its residuals are larger than a model-free
   estimate of the keypoint noise allows (`_rolling_consistent`: a foot that slides or bends);
5. the gauge: foot angle 0 when the shared shape's heel and toes are level.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from keypoints.nanstats import nanmedian
from keypoints.trajectory import rigid_pose as rp
from keypoints.trajectory.rigid_free import FreeFit, fit_free, rigid_residuals
from keypoints.trajectory.rigid_input import FOOT_NAMES, Prepared
from keypoints.trajectory.rigid_rolling import RollingFit, fit_rolling
from keypoints.trajectory.rigid_rollmodel import RollingProblem
from keypoints.trajectory.rigid_spline import (
    SplineFit,
    admissible,
    cp_path,
    lambda_grid,
    pooled_difference_noise_sd,
    robust_smooth,
)

_MIN_RESIDUALS = 20


@dataclass(frozen=True, kw_only=True)
class LegSettings:
    """The fusion settings the leg fit needs (from `FusionParams`)."""

    passes: int
    huber_k: float
    max_basis: int
    rolling: bool
    rolling_hats: int
    ground_sd_m: float
    ground_step_sd_m: float
    max_misfit_ratio: float
    keypoint_noise_weights: bool = False
    frame_noise: bool = True


@dataclass(frozen=True)
class StancePose:
    """A stance's fused foot: ankle (n, 2), foot angle (n,), noise SD, method, ground height.

    ``ground_m`` is the height, in the given frame, of the line the foot rolls on (0 unless
    the method is ``rigid_rolling``); ``ankle_m`` stays in the given frame.
    """

    ankle_m: np.ndarray
    gamma_rad: np.ndarray
    sigma_m: float
    method: str
    ground_m: float = 0.0


def _columns(values: np.ndarray, own: tuple[str, ...], names: tuple[str, ...],
             fill: float) -> np.ndarray:
    """Re-index axis 1 of ``values`` from the stance's keypoints ``own`` to ``names``."""
    out = np.full((values.shape[0], len(names), *values.shape[2:]), fill)
    for j, name in enumerate(own):
        out[:, names.index(name)] = values[:, j]
    return out


def _alignment(shape: np.ndarray, reference: np.ndarray) -> float:
    """Return δ with R(δ)·shape closest to ``reference`` (least squares about the ankle)."""
    both = np.isfinite(shape).all(axis=1) & np.isfinite(reference).all(axis=1)
    a, b = shape[both], reference[both]
    cross = float(np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]))
    return -float(np.arctan2(cross, float(np.sum(a * b))))


def _aligned(shapes: list[np.ndarray]) -> tuple[list[float], np.ndarray]:
    """Gauge offsets δ per stance and the median aligned shape (K, 2)."""
    ref = int(np.argmax([np.isfinite(s).all(axis=1).sum() for s in shapes]))
    deltas = [_alignment(s, shapes[ref]) for s in shapes]
    turned = np.stack([rp.rotate(np.nan_to_num(s), np.array([d]))[0] +
                       np.where(np.isfinite(s), 0.0, np.nan) for s, d in zip(shapes, deltas,
                                                                             strict=True)])
    median = np.asarray(nanmedian(turned, axis=0), dtype=float)
    median[0] = 0.0
    return deltas, np.nan_to_num(median)


def _problem(s: _Stance, delta: float, precision: np.ndarray) -> RollingProblem:
    """Build the rolling problem of one stance in the common gauge (γ shifted by −δ).

    Its keypoint weights are the prior ones × each keypoint's ``precision`` (K,).
    """
    basis = s.fit.basis
    return RollingProblem(points=s.points, weights=s.weights * precision[None],
                          gamma_design=basis.design(s.tau),
                          difference=basis.difference, lam=s.angle.lam,
                          gamma_coef=s.angle.coef - delta, ankle_m=s.fit.ankle_m,
                          sigma_m=s.fit.sigma_m)


@dataclass(frozen=True)
class _Stance:
    """A stance over the leg's keypoint names: its data, free fit and gauge offset."""

    tau: np.ndarray
    points: np.ndarray  # (n, K, 2)
    weights: np.ndarray  # (n, K) prior
    robust: np.ndarray  # (n, K) prior × the free fit's Huber weights
    shape_m: np.ndarray  # (K, 2), NaN for a keypoint the stance lacks
    fit: FreeFit
    angle: SplineFit  # the foot angle, smoothed with the leg's pooled λ


def _angle_data(s: _Stance) -> tuple[np.ndarray, np.ndarray]:
    """Per-frame Procrustes angles (unwrapped, NaN where unseen) and their inertia weights."""
    gamma, inertia = rp.frame_angles(s.points, s.robust, np.nan_to_num(s.shape_m))
    good = np.isfinite(gamma)
    return np.where(good, np.unwrap(np.where(good, gamma, 0.0)), np.nan), inertia


def _pooled_angles(stances: list[_Stance]) -> list[_Stance]:
    """Refit every stance's foot angle with one λ: the minimiser of the summed C_p curves.

    One walker's stances of one leg roll alike, and C_p summed over them selects the
    smoothing far more stably than one short stance's C_p alone. The λ must be admissible
    for every stance (`rigid_spline.admissible`: each fit stays near its data).
    """
    data = [_angle_data(s) for s in stances]
    designs = [s.fit.basis.design(s.tau) for s in stances]
    grids = [lambda_grid(b, w, s.fit.basis.penalty) for b, (_, w), s in
             zip(designs, data, stances, strict=True)]
    lams = np.median(np.stack(grids), axis=0)
    total, ok = np.zeros(len(lams)), np.ones(len(lams), dtype=bool)
    for b, (y, w), s in zip(designs, data, stances, strict=True):
        yy, ww = np.nan_to_num(y), np.where(np.isfinite(y), w, 0.0)
        path = cp_path(b, yy, ww, s.fit.basis.penalty, sigma=s.fit.sigma_m, lams=lams)
        total += path.cp
        ok &= admissible(path, yy, ww, s.fit.sigma_m)
    ok[-1] = True
    lam = float(lams[int(np.argmin(np.where(ok, total, np.inf)))])
    return [replace(s, angle=robust_smooth(s.fit.basis, s.tau, y, w, s.fit.sigma_m, lam=lam))
            for (y, w), s in zip(data, stances, strict=True)]


def _stance(st: Prepared, names: tuple[str, ...], settings: LegSettings) -> _Stance:
    """Free-fit a stance and re-index it over the leg's keypoint names."""
    fit = fit_free(st.tau, st.points, st.weights, st.names, passes=settings.passes,
                   huber_k=settings.huber_k, max_basis=settings.max_basis)
    return _Stance(tau=st.tau, points=_columns(st.points, st.names, names, np.nan),
                   weights=_columns(st.weights, st.names, names, 0.0),
                   robust=_columns(fit.weights, st.names, names, 0.0),
                   shape_m=_columns(fit.shape_m[None], st.names, names, np.nan)[0], fit=fit,
                   angle=fit.gamma_fit)


def _mad_sd(values: np.ndarray) -> float:
    """1.4826 × the median absolute value: a robust SD about 0 (0 for no values)."""
    return 1.4826 * float(np.median(np.abs(values))) if values.size else 0.0


def keypoint_precision(stances: list[_Stance]) -> np.ndarray:
    """Return each keypoint's weight (K,) in the rolling fit: (σ / σₖ)².

    σₖ is the robust SD (MAD about 0) of keypoint k's residuals from the leg's free rigid
    fits, pooled over its stances and both coordinates; σ that of every keypoint together.
    A pose estimator's foot points jitter more than its ankle (MediaPipe-like: 1.5×), and a
    keypoint weighted by its own noise is the least-squares optimum: the rolling residuals
    √w·r / σ become rₖ / σₖ. A keypoint with fewer than 20 residual coordinates keeps 1.
    (Over both legs' stances together the estimate has half the variance but came out
    worse: the legs' keypoints differ by perspective, the near foot's and the far one's.)
    """
    resid = [rigid_residuals(s.points, s.fit.ankle_m, s.fit.gamma_rad, np.nan_to_num(s.shape_m))
             for s in stances]
    seen = [s.weights > 0 for s in stances]
    sigma = _mad_sd(np.concatenate([r[m].ravel() for r, m in zip(resid, seen, strict=True)]))
    out = np.ones(stances[0].points.shape[1])
    for k in range(len(out)):
        r = np.concatenate([r_[:, k][m[:, k]].ravel() for r_, m in zip(resid, seen, strict=True)])
        sd = _mad_sd(r) if r.size >= _MIN_RESIDUALS else 0.0
        out[k] = (sigma / sd) ** 2 if sd > 0 and sigma > 0 else 1.0
    return out


def model_free_noise_sd(stances: list[_Stance], shape_m: np.ndarray, *, per_frame: bool = True
                        ) -> tuple[float, int]:
    """Return the keypoint noise SD (m) without a model in time, and the count it rests on.

    The larger of two estimates: the third differences in time (pooled over the leg's
    stances, keypoints and coordinates; white noise) and the residuals of each frame's own
    rigid pose (`rigid_pose.frame_residuals`, MAD, corrected for its 3 parameters a frame
    and the shape's 2(K − 1)). A detector's error that persists over frames (an AR(1) of
    correlation a between frames has third-difference variance (20 − 30a + 12a² − 2a³) σ²
    instead of 20 σ²: 0.43 σ at a = 0.72, 0.1 s at 30 fps) makes the first far too small; the
    second does not see the correlation in time, only the noise across the foot's keypoints.
    ``per_frame`` False: the third differences alone.
    """
    series = [s.points[:, k, c][s.weights[:, k] > 0] for s in stances
              for k in range(s.points.shape[1]) for c in range(2)]
    diff_sd, n_diff = pooled_difference_noise_sd(series)
    if not per_frame:
        return diff_sd, n_diff
    parts = [rp.frame_residuals(s.points, s.weights > 0, shape_m) for s in stances]
    resid = np.concatenate([r for r, _ in parts])
    dof = sum(d for _, d in parts) + 2 * (shape_m.shape[0] - 1)
    if resid.size <= dof + _MIN_RESIDUALS:
        return diff_sd, n_diff
    frame_sd = _mad_sd(resid) * float(np.sqrt(resid.size / (resid.size - dof)))
    if not np.isfinite(diff_sd) or frame_sd > diff_sd:
        return frame_sd, resid.size - dof
    return diff_sd, n_diff


def _rolling_consistent(stances: list[_Stance], rolled: list[RollingFit], *,
                        settings: LegSettings) -> bool:
    """Whether the rolling foot's residual SD agrees with a model-free noise SD.

    The model-free SD is `model_free_noise_sd`; the rolling SD from its residuals, corrected
    for its effective parameters. The rolling foot is rejected when its SD exceeds the other
    by more than ``settings.max_misfit_ratio`` or three combined standard errors (MAD-based,
    ≈ 1.17 / √N each), whichever is larger: a gross systematic misfit, a foot that bends or
    slides unevenly. The ratio is generous because the model-free SD runs low on a cleaned
    track (its interpolated gaps have no differences) and small perspective effects (a camera
    yawed 6°) leave a misfit of a few mm, while the free fit that would replace the rolling
    foot cannot find the ground (a 15–20 mm error). It is also rejected when its rolling line
    lies more than two prior SDs from the ground line: a foot sliding at a steady pace per
    radian rolled is kinematically a foot rolling on a lower line, and only that prior tells
    them apart.
    """
    ground_sd_m = settings.ground_sd_m
    if abs(float(np.mean([r.ground_m for r in rolled]))) > 2.0 * ground_sd_m:
        return False
    noise, n_diff = model_free_noise_sd(stances, rolled[0].shape_m,
                                        per_frame=settings.frame_noise)
    resid = np.concatenate([rigid_residuals(s.points, r.ankle_m, r.gamma_rad, r.shape_m)
                            [s.weights > 0].ravel() for s, r in zip(stances, rolled,
                                                                    strict=True)])
    k = stances[0].points.shape[1]
    dof = sum(s.angle.edf + 2 for s in stances) + 3 + np.count_nonzero(rolled[0].rho_m > 1e-9) \
        + 2 * (k - 1)
    if not (np.isfinite(noise) and resid.size > dof + 1):
        return False
    rolling_sd = 1.4826 * float(np.median(np.abs(resid))) * np.sqrt(resid.size /
                                                                      (resid.size - dof))
    tolerance = 3.0 * 1.1658 * np.sqrt(1.0 / resid.size + 1.0 / n_diff)
    return bool(rolling_sd <= noise * max(1.0 + tolerance, settings.max_misfit_ratio))


def fit_leg(stances: list[Prepared], settings: LegSettings) -> list[StancePose]:
    """Fuse a leg's stances that have foot points (see the module docstring).

    Parameters
    ----------
    stances : list of Prepared
        Each with at least one foot point besides the ankle.
    settings : LegSettings

    Returns
    -------
    list of StancePose
        In the order given; method ``rigid_rolling`` or ``rigid_foot`` (the same for all).
    """
    names = tuple(n for n in FOOT_NAMES if any(n in st.names for st in stances))
    legs = [_stance(st, names, settings) for st in stances]
    deltas, shape = _aligned([s.shape_m for s in legs])
    method = "rigid_foot"
    gammas = [s.fit.gamma_rad - d for s, d in zip(legs, deltas, strict=True)]
    ankles = [s.fit.ankle_m for s in legs]
    grounds = [0.0] * len(legs)
    if settings.rolling:
        legs = _pooled_angles(legs)
        precision = keypoint_precision(legs) if settings.keypoint_noise_weights else \
            np.ones(len(names))
        probs = tuple(_problem(s, d, precision) for s, d in zip(legs, deltas, strict=True))
        rolled = fit_rolling(probs, shape, n_hats=settings.rolling_hats,
                             ground_sd_m=settings.ground_sd_m,
                             ground_step_sd_m=settings.ground_step_sd_m)
        if _rolling_consistent(legs, rolled, settings=settings):
            method, shape = "rigid_rolling", rolled[0].shape_m
            gammas, ankles = [r.gamma_rad for r in rolled], [r.ankle_m for r in rolled]
            grounds = [r.ground_m for r in rolled]
    level = rp.level_gauge(shape, names)
    level = float(np.median(np.concatenate(gammas))) if level is None else level
    return [StancePose(a, g - level, s.fit.sigma_m, method, y0)
            for a, g, s, y0 in zip(ankles, gammas, legs, grounds, strict=True)]
