"""The pixel aspect from the walker's body: thigh and shank keep their lengths as they swing.

A picture whose pixels are not square (an anamorphic 4:3 picture shown 16:9) stretches x by
the pixel aspect a about some column. A segment of true image vector (u, v) is then measured
as (dx, dy) = (a u, v), and its length² dx² / a² + dy² is constant only for the right a: the
thigh and shank swing ±25–45° from vertical in every stride, so with a wrong a each segment's
length rises and falls with its angle. The knee's flexion does not matter (each segment is
rigid), nor the walker's changing distance to a yawed camera (a slow scale common to every
segment, modelled as a cubic in time), nor the two legs' different depths (each segment has
its own length).

Model, per segment j ∈ {L, R} × {hip–knee, knee–ankle} and frame i::

    ½ log(dx² e^(−2θ) + dy²) = c_j + g(t_i) + noise,    θ = log a,

g a cubic without constant. Fitted by robust least squares (soft-L1, scale from the residuals'
MAD), started from the best θ of a grid (so that swaps and outliers cannot lead it to a local
minimum). The standard error is a delete-one-block jackknife over `_BLOCKS` contiguous blocks
of the clip: the residuals are correlated in time (a keypoint's bias follows the pose), which
the Jacobian's SE would ignore. The four segments are also fitted each on its own: when
their estimates disagree beyond their SEs (a pose estimator's pose-dependent errors: real
MediaPipe hips), the SE is multiplied by their Birge ratio √(χ² / dof). Pure functions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from keypoints.errors import ParameterError

SEGMENTS = (("LHip", "LKnee"), ("LKnee", "LAnkle"), ("RHip", "RKnee"), ("RKnee", "RAnkle"))
_GRID_LOG = np.linspace(np.log(0.5), np.log(2.0), 281)  # 0.5 % steps
_TREND_DEGREE = 3
_BLOCKS = 10
_MIN_SAMPLES = 40  # per segment
# The grid search's screening (`_screen_spreads`): its spreads' error bound, the design's
# largest condition number it is used on, and its chunk size (values of log length at once).
_SCREEN_TOL = 1e-7
_SCREEN_COND = 1e4
_SCREEN_CELLS = 1 << 21


@dataclass(frozen=True)
class AspectEstimate:
    """The pixel aspect seen in the walker's leg segments.

    Attributes
    ----------
    aspect : float
        Measured x over true x (1: square pixels; 4/3: a 4:3 picture shown 16:9); NaN when
        the segments cannot give it (fewer than `_MIN_SAMPLES` samples of every segment).
    se : float
        Its standard error (delete-one-block jackknife); inf when not estimated.
    n_samples : int
        Segment samples used (all four segments together).
    spread_square : float
        Robust SD (1.4826 MAD) of the segments' log lengths about the model with a = 1.
    spread_fitted : float
        The same at the fitted aspect.
    birge_ratio : float
        √(χ² / dof) of the four segments' own estimates about the joint one; ``se``
        includes it when > 1.
    """

    aspect: float
    se: float
    n_samples: int
    spread_square: float
    spread_fitted: float
    birge_ratio: float = 1.0

    def __post_init__(self) -> None:
        if not (np.isnan(self.aspect) or self.aspect > 0) or not self.se >= 0:
            raise ParameterError(f"AspectEstimate: aspect {self.aspect!r} must be > 0 and se "
                                 f"{self.se!r} ≥ 0")

    def significant(self, tolerance: float, sigmas: float) -> bool:
        """Whether a ± sigmas · SE lies wholly outside 1 ± tolerance (relative)."""
        if not np.isfinite(self.aspect) or not np.isfinite(self.se):
            return False
        return bool(abs(np.log(self.aspect)) - sigmas * self.se / self.aspect > tolerance)


@dataclass(frozen=True)
class _Samples:
    """Segment vectors: dx, dy (px), segment index j and normalised time τ ∈ [−1, 1]."""

    dx: np.ndarray
    dy: np.ndarray
    j: np.ndarray
    tau: np.ndarray
    block: np.ndarray


def segment_samples(xy_px: np.ndarray, names: tuple[str, ...],
                    valid: np.ndarray | None = None) -> _Samples:
    """Collect the walker's hip–knee and knee–ankle vectors over all frames.

    Parameters
    ----------
    xy_px : ndarray, shape (n, K, 2)
        The walker's keypoints (px), NaN where missing.
    names : tuple of str
        Keypoint names, length K.
    valid : ndarray of bool, shape (n, K), optional
        Keypoints to use (e.g. not interpolated); default all finite ones.
    """
    n = xy_px.shape[0]
    tau = np.linspace(-1.0, 1.0, n) if n > 1 else np.zeros(n)
    block = np.minimum((np.arange(n) * _BLOCKS) // max(n, 1), _BLOCKS - 1)
    parts: list[tuple[np.ndarray, ...]] = []
    for j, (a, b) in enumerate(SEGMENTS):
        if a not in names or b not in names:
            continue
        ia, ib = names.index(a), names.index(b)
        d = xy_px[:, ib] - xy_px[:, ia]
        ok = np.isfinite(d).all(axis=1) & (np.hypot(d[:, 0], d[:, 1]) > 1.0)
        if valid is not None:
            ok &= valid[:, ia] & valid[:, ib]
        if ok.sum() >= _MIN_SAMPLES:
            parts.append((d[ok, 0], d[ok, 1], np.full(ok.sum(), j), tau[ok], block[ok]))
    if not parts:
        empty = np.zeros(0)
        return _Samples(empty, empty, empty.astype(int), empty, empty.astype(int))
    dx, dy, jj, tt, bb = (np.concatenate(c) for c in zip(*parts, strict=True))
    return _Samples(dx, dy, jj.astype(int), tt, bb.astype(int))


def _design(s: _Samples) -> np.ndarray:
    """Linear part of the model: one column per segment, then τ, τ², τ³."""
    segs = np.unique(s.j)
    cols = [(s.j == j).astype(float) for j in segs]
    cols += [s.tau ** p for p in range(1, _TREND_DEGREE + 1)]
    return np.column_stack(cols)


def _log_length(s: _Samples, theta: float) -> np.ndarray:
    """½ log(dx² e^(−2θ) + dy²) of each sample."""
    return 0.5 * np.log(s.dx ** 2 * np.exp(-2.0 * theta) + s.dy ** 2)


def _linear_residuals(s: _Samples, design: np.ndarray, theta: float) -> np.ndarray:
    """Residuals after the least-squares lengths and trend at a fixed θ."""
    y = _log_length(s, theta)
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    return np.asarray(y - design @ coef)


def _robust_sd(r: np.ndarray) -> float:
    """1.4826 × the median absolute deviation from the median."""
    return float(1.4826 * np.median(np.abs(r - np.median(r))))


def _grid_start(s: _Samples, design: np.ndarray) -> tuple[float, float]:
    """Return the grid θ whose residuals have the smallest robust spread, and that spread.

    The spreads of `_linear_residuals` at every grid θ, found exactly as that loop would: the
    grid's spreads are screened at once (`_screen_spreads`, within `_SCREEN_TOL` of the exact
    ones), and only the θ within twice that of the least are computed exactly. The first θ of
    least exact spread is among them, so the result is bit for bit the loop's.
    """
    approx = _screen_spreads(s, design)
    near = (np.arange(len(_GRID_LOG)) if approx is None
            else np.flatnonzero(approx <= approx.min() + 2.0 * _SCREEN_TOL))
    exact = [_robust_sd(_linear_residuals(s, design, float(_GRID_LOG[i]))) for i in near]
    best = int(np.argmin(exact))
    return float(_GRID_LOG[near[best]]), exact[best]


def _screen_spreads(s: _Samples, design: np.ndarray) -> np.ndarray | None:
    """Return the robust spreads (G,) of the residuals at every grid θ, within `_SCREEN_TOL`.

    One orthonormal basis of the design's columns projects all θ's log lengths (in chunks of
    at most `_SCREEN_CELLS` values). Its residuals differ from `np.linalg.lstsq`'s by at most
    about ε · cond · ‖y‖ (4e-9 for cond = `_SCREEN_COND` and 10⁵ samples of log length ≤ 10;
    1e-14 measured on 100–1200 samples), and a median or a MAD moves by at most twice the
    largest change: well within the tolerance. None when the design is worse conditioned
    (rank-deficient, or τ over a sliver of the clip): then no screening.
    """
    u, sv, _ = np.linalg.svd(design, full_matrices=False)
    if not sv[-1] > sv[0] / _SCREEN_COND:
        return None
    chunk = max(1, _SCREEN_CELLS // len(design))
    out = []
    for start in range(0, len(_GRID_LOG), chunk):
        theta = _GRID_LOG[start:start + chunk]
        y = 0.5 * np.log(s.dx[:, None] ** 2 * np.exp(-2.0 * theta) + s.dy[:, None] ** 2)
        r = y - u @ (u.T @ y)
        out.append(1.4826 * np.median(np.abs(r - np.median(r, axis=0)), axis=0))
    return np.concatenate(out)


def _fit_theta(s: _Samples, start: float, scale: float) -> float:
    """Robust (soft-L1) least squares of θ, the lengths and the trend, from θ = ``start``."""
    design = _design(s)
    coef0, *_ = np.linalg.lstsq(design, _log_length(s, start), rcond=None)

    def residuals(p: np.ndarray) -> np.ndarray:
        return np.asarray(_log_length(s, p[0]) - design @ p[1:])

    fit = least_squares(residuals, np.concatenate([[start], coef0]), loss="soft_l1",
                        f_scale=scale, x_scale="jac")
    if not fit.success:
        raise ArithmeticError(f"pixel aspect fit did not converge: {fit.message}")
    return float(fit.x[0])


def _subset(s: _Samples, keep: np.ndarray) -> _Samples:
    """Return the samples where ``keep`` is true."""
    return _Samples(s.dx[keep], s.dy[keep], s.j[keep], s.tau[keep], s.block[keep])


def _jackknife(s: _Samples, scale: float, start: float | None = None) -> tuple[float, float]:
    """Return θ and its delete-one-block jackknife SE, from ``start`` or the grid's best."""
    start = _grid_start(s, _design(s))[0] if start is None else start
    theta = _fit_theta(s, start, scale)
    blocks = np.unique(s.block)
    jack = np.array([_fit_theta(_subset(s, s.block != b), theta, scale) for b in blocks])
    m = len(blocks)
    return theta, float(np.sqrt((m - 1) / m * np.sum((jack - jack.mean()) ** 2)))


def _birge_ratio(s: _Samples, theta: float, scale: float) -> float:
    """√(χ² / dof) of the segments' own θ about the joint one (1: they agree within SE)."""
    segs = np.unique(s.j)
    if len(segs) < 2:
        return 1.0
    own = [_jackknife(_subset(s, s.j == j), scale) for j in segs]
    chi2 = sum(((th - theta) / max(se, 1e-12)) ** 2 for th, se in own)
    return float(np.sqrt(chi2 / (len(segs) - 1)))


def estimate_pixel_aspect(xy_px: np.ndarray, names: tuple[str, ...],
                          valid: np.ndarray | None = None) -> AspectEstimate:
    """Estimate the pixel aspect a and its SE from the walker's leg segments (see top).

    Parameters
    ----------
    xy_px : ndarray, shape (n, K, 2)
        The walker's keypoints over all frames (px, image frame), NaN where missing.
    names : tuple of str
        Keypoint names (``LHip``, ``LKnee``, ``LAnkle`` and the ``R`` ones are used).
    valid : ndarray of bool, shape (n, K), optional
        Keypoints to use; default every finite one.

    Returns
    -------
    AspectEstimate
        NaN aspect (inf SE) when no segment has `_MIN_SAMPLES` samples. The SE is the
        joint fit's jackknife SE times the Birge ratio of the four segments' own estimates
        when they disagree beyond their SEs (pose-dependent keypoint errors, which no
        resampling of the clip sees: a real clip's thigh and shank can give 1.46 and 1.15).
    """
    s = segment_samples(xy_px, names, valid)
    if len(s.dx) == 0:
        return AspectEstimate(np.nan, np.inf, 0, np.nan, np.nan)
    design = _design(s)
    start, spread = _grid_start(s, design)
    scale = max(spread, 1e-4)
    theta, se_theta = _jackknife(s, scale, start)
    birge = _birge_ratio(s, theta, scale)
    aspect = float(np.exp(theta))
    return AspectEstimate(aspect, aspect * se_theta * max(birge, 1.0), len(s.dx),
                          _robust_sd(_linear_residuals(s, design, 0.0)),
                          _robust_sd(_linear_residuals(s, design, theta)), birge)


def stretch_x(points_px: np.ndarray, factor: float, centre_px: float) -> np.ndarray:
    """Return a copy with x mapped to ``centre + factor · (x − centre)`` (y, confidence kept).

    Parameters
    ----------
    points_px : ndarray, shape (..., ≥2)
        x in the first column of the last axis.
    factor : float
        1 / a undoes a pixel aspect a.
    centre_px : float
        The column kept in place.
    """
    out = np.array(points_px, dtype=float, copy=True)
    out[..., 0] = centre_px + factor * (out[..., 0] - centre_px)
    return out
