"""Stance-aware smoothing: a leg's stance keypoints fused as one rigid foot rolling on the ground.

During a stance the ankle, heel and toes move as one rigid body (DESIGN §3), so every foot
keypoint informs the ankle; and the foot rolls without slip on the ground, so its ankle path is
a function of its angle, the same for every stance of that leg. Only a stance's own samples
(heel strike to toe-off) enter its trajectories: nothing is smoothed across the events.

- `keypoints.trajectory.rigid_free`: per stance, the body-frame shape (keypoint offsets from the
  ankle) and a smooth pose, foot angle and ankle as P-splines in time (smoothing by C_p with
  the keypoint noise from the rigid residuals, so it cannot vanish; Huber weights against
  outliers and swapped foot points; confidences as prior weights);
- `keypoints.trajectory.rigid_rolling`: the rolling foot (h + h″ = ρ ≥ 0, ẋ_A = h γ̇), shared by
  the stances given together, fitted by robust nonlinear least squares;
- `keypoints.trajectory.rigid_leg`: the two combined, the rolling foot kept unless C_p prefers
  the free fits;
- the hip: a P-spline with a third-difference penalty (a quadratic in the limit), C_p; the leg
  angle θ = atan2(x_hip − x_ankle, y_hip − y_ankle) from the fused hip and ankle (DESIGN §2).

Without foot points (COCO-18) the ankle is smoothed alone (method ``ankle_spline``, foot angle
NaN).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from keypoints.errors import ParameterError
from keypoints.params import _FromDict
from keypoints.trajectory.rigid_free import smooth_xy, xy_noise
from keypoints.trajectory.rigid_input import Prepared, StanceInput, prepare
from keypoints.trajectory.rigid_leg import LegSettings, StancePose, fit_leg
from keypoints.trajectory.rigid_spline import spline_basis

__all__ = ["METHODS", "FusedStance", "FusionParams", "StanceInput", "fuse_stance",
           "fuse_stances"]

METHODS = ("rigid_rolling", "rigid_foot", "ankle_spline")


@dataclass(frozen=True, kw_only=True)
class FusionParams(_FromDict):
    """How a stance's keypoints are fused.

    Parameters
    ----------
    passes : int
        Alternations of shape and pose estimation in the free fit (each refines the other).
    huber_k : float
        Huber threshold in noise SDs: keypoints farther from the rigid foot are down-weighted.
    max_basis : int
        Most B-spline basis functions per stance (the C_p-chosen penalty sets the smoothness).
    min_foot_samples : int
        A foot point seen in fewer stance samples is ignored.
    rolling : bool
        Try the rolling foot (else the free rigid fit only).
    rolling_hats : int
        Hat functions of the rolling foot's radius of curvature ρ(γ) over the foot angles seen.
    ground_sd_m : float
        Prior SD of the mean height of the line the foot rolls on about the given ground line
        y = 0 (m): the ground line's own uncertainty.
    ground_step_sd_m : float
        Prior SD of one stance's rolling-line height about that mean (m): how far the ground
        line may be off at one footfall and not the others (slope, local scale).
    max_misfit_ratio : float
        The rolling foot is replaced by the free fits when its residual SD exceeds the
        keypoints' model-free noise SD by more than this factor
        (`keypoints.trajectory.rigid_leg`).
    frame_noise : bool
        That noise SD is the larger of the third differences in time and each frame's own
        rigid-pose residuals (`rigid_leg.model_free_noise_sd`: a detector's errors that persist
        over frames hide from third differences); False: the third differences alone (white
        noise; the trajectory stage's choice for a low-passed track, whose differences are the
        filter's).
    keypoint_noise_weights : bool
        Weight each keypoint in the rolling fit by its own noise, (σ / σₖ)² from the leg's free
        fits (`keypoints.trajectory.rigid_leg.keypoint_precision`). Off by default: on the
        generator's cases it lowers the stance height RMS on 7 of 8 case means of
        `tests/benchmarks/bench_heights.py` (noise_2 2.55 → 2.34 mm; 35 of 48 cells better, 4
        worse by 0.20–0.52 mm), but over 60 drawn sequences (`bench_stress.py --fuzz`) the
        fitted foot's mean profile error grows (6.7 → 7.2 and 9.0 → 10.6 mm) and three far-off
        feet turn plausible (docs/ARCHITECTURE.md, *Stance heights over seeds*).
    """

    passes: int = 3
    huber_k: float = 1.345
    max_basis: int = 12
    min_foot_samples: int = 4
    rolling: bool = True
    rolling_hats: int = 8
    ground_sd_m: float = 0.03
    ground_step_sd_m: float = 0.003
    max_misfit_ratio: float = 2.0
    keypoint_noise_weights: bool = False
    frame_noise: bool = True

    def __post_init__(self) -> None:
        for name in ("passes", "huber_k", "min_foot_samples", "ground_sd_m",
                     "ground_step_sd_m", "max_misfit_ratio"):
            if not getattr(self, name) > 0:
                raise ParameterError(f"FusionParams.{name} must be > 0, got "
                                     f"{getattr(self, name)!r}")
        if self.max_basis < 4 or self.rolling_hats < 2:
            raise ParameterError(f"FusionParams: max_basis must be >= 4 and rolling_hats >= 2, "
                                 f"got {self.max_basis} and {self.rolling_hats}")

    def leg_settings(self) -> LegSettings:
        """Return the settings of `keypoints.trajectory.rigid_leg.fit_leg`."""
        return LegSettings(passes=self.passes, huber_k=self.huber_k, max_basis=self.max_basis,
                           rolling=self.rolling, rolling_hats=self.rolling_hats,
                           ground_sd_m=self.ground_sd_m,
                           ground_step_sd_m=self.ground_step_sd_m,
                           max_misfit_ratio=self.max_misfit_ratio,
                           keypoint_noise_weights=self.keypoint_noise_weights,
                           frame_noise=self.frame_noise)


@dataclass(frozen=True)
class FusedStance:
    """One stance after fusion, ground frame (x forward, y up above the ground line), metres.

    Attributes
    ----------
    ankle_xy_m, hip_xy_m : ndarray, shape (n, 2)
        Fused ankle and smoothed hip at every stance sample; y above the ground the foot
        rolls on (the given ground line raised by ``ground_m``).
    leg_angle_rad : ndarray, shape (n,)
        Hip–ankle line from the vertical, positive when the hip is ahead of the ankle.
    foot_angle_rad : ndarray, shape (n,)
        Rotation of the rigid foot, > 0 rolled toward the toe, 0 when its heel and toe
        keypoints are level (without a heel or toes: 0 at the median orientation); NaN with
        ``method == "ankle_spline"``.
    noise_sd_m : float
        Estimated noise SD of one keypoint coordinate at confidence 1.
    method : str
        ``rigid_rolling``, ``rigid_foot`` or ``ankle_spline``.
    ground_m : float
        Height of the line the foot rolls on (no slip: the contact is the foot's instantaneous
        centre of rotation) above the given ground line, estimated by ``rigid_rolling``; 0 for
        the other methods. The keypoints sit above the sole, so a ground line fitted through
        them lies above the real ground: this is that offset, negative then.
    """

    ankle_xy_m: np.ndarray
    hip_xy_m: np.ndarray
    leg_angle_rad: np.ndarray
    foot_angle_rad: np.ndarray
    noise_sd_m: float
    method: str
    ground_m: float = 0.0

    def __post_init__(self) -> None:
        n = len(self.leg_angle_rad)
        for name in ("ankle_xy_m", "hip_xy_m"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (n, 2) or not np.isfinite(value).all():
                raise ParameterError(f"FusedStance.{name} must be a finite ({n}, 2) array")
        if not np.isfinite(self.leg_angle_rad).all() or np.shape(self.foot_angle_rad) != (n,):
            raise ParameterError("FusedStance: leg angle not finite or foot angle misshaped")
        if self.method not in METHODS or not (np.isfinite(self.noise_sd_m)
                                              and self.noise_sd_m >= 0):
            raise ParameterError(f"FusedStance: bad method {self.method!r} or noise "
                                 f"{self.noise_sd_m!r}")


def _ankle_only(st: Prepared, params: FusionParams) -> StancePose:
    """Smooth the ankle alone (no foot points)."""
    ankle_raw = np.where(st.weights[:, :1] > 0, st.points[:, 0], np.nan)
    sigma = xy_noise(ankle_raw)
    ankle, _ = smooth_xy(spline_basis(len(st.tau), 2, params.max_basis), st.tau, ankle_raw,
                         st.weights[:, 0], sigma)
    return StancePose(ankle, np.full(len(st.tau), np.nan), sigma, "ankle_spline")


def _assemble(st: Prepared, pose: StancePose, params: FusionParams) -> FusedStance:
    """Smooth the hip and build the stance's result."""
    hip_raw = np.where(st.hip_weights[:, None] > 0, st.hip, np.nan)
    hip, _ = smooth_xy(spline_basis(len(st.tau), 3, params.max_basis), st.tau, hip_raw,
                       st.hip_weights, xy_noise(hip_raw))
    ankle = pose.ankle_m
    leg = np.arctan2(hip[:, 0] - ankle[:, 0], hip[:, 1] - ankle[:, 1])
    lift = np.array([0.0, pose.ground_m])
    return FusedStance(ankle_xy_m=ankle - lift, hip_xy_m=hip - lift, leg_angle_rad=leg,
                       foot_angle_rad=pose.gamma_rad, noise_sd_m=float(pose.sigma_m),
                       method=pose.method, ground_m=float(pose.ground_m))


def fuse_stances(stances: Sequence[StanceInput], params: FusionParams | None = None
                 ) -> tuple[FusedStance, ...]:
    """Fuse the stances of one leg (one foot): shared shape and rolling, a pose per stance.

    Parameters
    ----------
    stances : sequence of StanceInput
        The leg's stances, each heel strike to toe-off (see `fuse_stance` for the arrays).
        Give one leg's stances only: they are assumed to be the same foot.
    params : FusionParams, optional

    Returns
    -------
    tuple of FusedStance
        In the order given. Stances without foot points get ``ankle_spline``; the others share
        one method, ``rigid_rolling`` or ``rigid_foot``.

    Raises
    ------
    ParameterError
        Misshaped arrays, missing ``ankle``/``hip`` keys, or times that do not increase.
    NoStanceError
        In some stance the ankle (with the foot points) or the hip is seen in fewer than 4
        samples.
    """
    params = params or FusionParams()
    prepared = [prepare(st, params.min_foot_samples) for st in stances]
    feet = [i for i, st in enumerate(prepared) if len(st.names) > 1]
    poses = {i: _ankle_only(st, params) for i, st in enumerate(prepared) if i not in feet}
    if feet:
        fitted = fit_leg([prepared[i] for i in feet], params.leg_settings())
        poses.update(zip(feet, fitted, strict=True))
    return tuple(_assemble(st, poses[i], params) for i, st in enumerate(prepared))


def fuse_stance(t_s: np.ndarray, points_m: Mapping[str, np.ndarray],
                confidence: Mapping[str, np.ndarray] | None = None, *,
                params: FusionParams | None = None) -> FusedStance:
    """Fuse one stance's keypoints into a smooth ankle, hip, leg angle and foot angle.

    Parameters
    ----------
    t_s : ndarray, shape (n,)
        Sample times of one stance, heel strike to toe-off (s), strictly increasing, n ≥ 4.
    points_m : Mapping[str, ndarray (n, 2)]
        Ground-frame keypoints (m; x forward, y up above the ground line), NaN where missing:
        ``"ankle"`` and ``"hip"`` required; ``"heel"``, ``"big_toe"``, ``"small_toe"`` used
        when present (``"knee"`` ignored).
    confidence : Mapping[str, ndarray (n,)], optional
        Detector confidences, used as prior weights (clipped to [0, 1]); None: all 1.
    params : FusionParams, optional

    Returns
    -------
    FusedStance
        As `fuse_stances` for this stance alone (the rolling foot then has only it to learn
        from; pass a leg's stances together to `fuse_stances` to share the foot).

    Raises
    ------
    ParameterError, NoStanceError
        As `fuse_stances`.
    """
    return fuse_stances([StanceInput(t_s=t_s, points_m=points_m, confidence=confidence)],
                        params)[0]
