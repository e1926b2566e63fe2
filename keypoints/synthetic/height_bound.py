"""The Cramér–Rao bound on a rolling foot's stance ankle heights, at a synthetic truth.

The model is the trajectory stage's rolling fit (`keypoints.trajectory.rigid_rollmodel`):
unknown, a foot's rolling function h(γ) = A sin γ + B cos γ + Σ ρⱼ Pⱼ(γ) on the stage's
curvature hats (a hat at ρⱼ = 0 held there: its bound active), the body-frame shape of its
foot points about the ankle, each leg's floor ȳ_g, and per stance the foot angle's spline
coefficients, the start x₀ and the line's deviation e; the stage's priors count as
information (ȳ_g ~ N(0, 10 mm) per leg, e ~ N(0, 3 mm), ρⱼ ~ N(0, 1 m), the foot angle's
roughness λ‖Dc‖² / σ̂² with the stage's λ and σ̂: a Bayesian bound, van Trees, evaluated at
the truth). Known: the ground frame, which samples are in stance, and the noise: independent
coordinates with the generator's SDs and law (`Noise`). Several legs may share one foot
(h and shape), each keeping its floor: the stage's assumption when it levels both legs on one
sole (`keypoints.trajectory.leg_floors`).

The height is the stage's, the ankle above its rolling line, h(γ(t)); its bound at a sample
is gᵀ F⁻¹ g, g its gradient and F the Fisher information (the model's Jacobian at the truth,
rows weighted by each coordinate's information, plus the priors' rows).
`tests/benchmarks/bench_height_bound.py` compares it with the stage.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares, lsq_linear
from threadpoolctl import threadpool_limits

from keypoints.synthetic.body import leg_points
from keypoints.synthetic.truth import Truth
from keypoints.trajectory.rigid_rolling import RollingBasis, rolling_basis
from keypoints.trajectory.rigid_rollmodel import (
    Layout,
    Priors,
    RollingProblem,
    jacobian,
    predict,
    residuals,
)

_NAMES = {"ankle": "Ankle", "heel": "Heel", "big_toe": "BigToe", "small_toe": "SmallToe",
          "hip": "Hip"}
_FOOT_POINTS = ("heel", "big_toe", "small_toe")
_N_HATS = 8  # FusionParams.rolling_hats
#: The stage's priors: FusionParams.ground_sd_m, ground_step_sd_m; rigid_rolling's ρ prior.
PRIORS = Priors(ground_sd_m=0.01, step_sd_m=0.003, rho_sd_m=1.0)
_ACTIVE_M = 1e-6  # a hat's ρ below this is at its bound (held at 0)


@dataclass(frozen=True)
class LegRecord:
    """One rolling fit of the stage: its stances' samples and problems."""

    t_s: tuple[np.ndarray, ...]
    names: tuple[str, ...]
    present: tuple[np.ndarray, ...]  # (n, K) bool per stance
    probs: tuple[RollingProblem, ...]
    methods: tuple[str, ...]


@dataclass(frozen=True)
class Noise:
    """The generator's keypoint noise: ankle SD (m), foot-point factor, tail dof (None: normal)."""

    sd_m: float
    foot_factor: float
    tail_dof: float | None

    def information(self, name: str) -> float:
        """Fisher information per coordinate (1/m²) of keypoint ``name`` (stage name)."""
        sd = self.sd_m * (self.foot_factor if name in _FOOT_POINTS else 1.0)
        nu = self.tail_dof
        gain = 1.0 if nu is None else (nu + 1) * nu / ((nu + 3) * (nu - 2))
        return gain / sd**2


def true_points(truth: Truth, leg: str, t_s: np.ndarray, names: tuple[str, ...]
                ) -> tuple[np.ndarray, np.ndarray]:
    """Noise-free keypoints (n, K, 2) in the truth's ground frame (m) and the foot angle (n,)."""
    gait = truth.gait
    assert gait is not None
    phase = truth.phase(t_s)
    pts = leg_points(gait, 0 if leg == "R" else 1, phase, gait.hip(phase))
    motion = gait.leg(0 if leg == "R" else 1, phase)
    return np.stack([pts[_NAMES[n]] for n in names], axis=1), motion.gamma_rad


def _design_problem(prob: RollingProblem, points: np.ndarray, present: np.ndarray,
                    gamma: np.ndarray, *, noise: Noise, names: tuple[str, ...],
                    perframe: bool) -> RollingProblem:
    """Return a stance's problem at the truth: true points, information weights, its prior."""
    info = np.array([noise.information(n) for n in names])
    weights = present * info[None] * noise.sd_m**2  # rows √w / σ = √information
    if perframe:
        n = len(gamma)
        design, diff, lam = np.eye(n), np.zeros((0, n)), 0.0
    else:  # the stage's prior precision λ / σ̂² on D c, with σ = the ankle's SD here
        design, diff = prob.gamma_design, prob.difference
        lam = prob.lam * (noise.sd_m / prob.sigma_m) ** 2
    coef = np.linalg.lstsq(design, gamma, rcond=None)[0]
    return RollingProblem(points=points, weights=weights, gamma_design=design, difference=diff,
                          lam=lam, gamma_coef=coef, ankle_m=points[:, 0], sigma_m=noise.sd_m)


def _start(probs: list[RollingProblem], basis: RollingBasis, lay: Layout,
           shape_cs2: np.ndarray) -> np.ndarray:
    """Return the model's parameters at the truth.

    The true shape and floors (0), each stance's foot-angle coefficients the least-squares fit
    of its design to the true angles, h's coefficients that of its columns (ρ ≥ 0) to the true
    heights at those angles, x₀ the mean of the true ankle x less the model's advance.
    """
    gam = [p.gamma_design @ p.gamma_coef for p in probs]
    h_cols = np.vstack([basis.columns(g)[0] for g in gam])
    lower = np.full(basis.n_coef, -np.inf)
    lower[2:] = 0.0
    y = np.concatenate([p.ankle_m[:, 1] for p in probs])
    coef = lsq_linear(h_cols, y, bounds=(lower, np.inf)).x
    v = np.zeros(lay.size)
    v[:lay.nc], v[lay.nc:lay.ground] = coef, shape_cs2.ravel()
    for s, (p, g) in enumerate(zip(probs, gam, strict=True)):
        x0 = float(np.mean(p.ankle_m[:, 0] - basis.columns(g)[2] @ coef))
        v[lay.stance_slice(s)] = np.concatenate([p.gamma_coef, [x0, 0.0]])
    return v


def _height_gradients(v: np.ndarray, probs: list[RollingProblem], basis: RollingBasis,
                      lay: Layout) -> list[np.ndarray]:
    """Per stance, d(y_A − y_g)/dv at each sample: (n, P) (h's columns and h′ dγ/dc)."""
    coef = v[:lay.nc]
    out = []
    for s, p in enumerate(probs):
        gamma = p.gamma_design @ lay.stance(v, s)[0]
        h_cols, dh_cols, _ = basis.columns(gamma)
        g = np.zeros((len(gamma), lay.size))
        g[:, :lay.nc] = h_cols
        block = lay.stance_slice(s)
        g[:, block.start:block.stop - 2] = (dh_cols @ coef)[:, None] * p.gamma_design
        out.append(g)
    return out


@dataclass(frozen=True)
class FootBound:
    """Per stance: the bound's variance at each sample (m²) and of the stance's mean (m²)."""

    sample_var: tuple[np.ndarray, ...]
    offset_var: tuple[float, ...]
    bias: tuple[np.ndarray, ...]  # the model at the truth minus the true height (m)


def _body_shape(pts: np.ndarray, gamma: np.ndarray) -> np.ndarray:
    """Body-frame offsets (K − 1, 2) of the foot points: the first sample unrotated."""
    rel = pts[0, 1:] - pts[0, :1]
    s, c = np.sin(gamma[0]), np.cos(gamma[0])
    return np.stack([c * rel[:, 0] - s * rel[:, 1], s * rel[:, 0] + c * rel[:, 1]], axis=-1)


def _floor_columns(jac: np.ndarray, probs: list[RollingProblem], legs: list[str], lay: Layout
                   ) -> np.ndarray:
    """Append a floor offset per leg after the first (its own ȳ_g: a column and its prior row).

    The first leg's floor is ȳ_g, another leg's ȳ_g + δ: δ's column is ȳ_g's on that leg's
    stances' rows, and its prior row (ȳ_g + δ) / σ_g, so that each floor has the prior N(0, σ_g).
    """
    sizes = [p.points.shape[0] * p.points.shape[1] * 2 + p.difference.shape[0] + 1
             for p in probs]
    owner = np.repeat(np.arange(len(probs)), sizes)
    extra_cols, extra_rows = [], []
    for leg in sorted(set(legs))[1:]:
        mine = np.flatnonzero(np.array(legs) == leg)
        col = np.zeros(jac.shape[0])
        rows = np.isin(owner, mine)
        col[:len(owner)][rows] = jac[:len(owner), lay.ground][rows]
        extra_cols.append(col)
        row = np.zeros(jac.shape[1] + len(set(legs)) - 1)
        row[lay.ground] = row[jac.shape[1] + len(extra_cols) - 1] = 1.0 / PRIORS.ground_sd_m
        extra_rows.append(row)
    out = np.column_stack([jac, *extra_cols]) if extra_cols else jac
    return np.vstack([out, *extra_rows]) if extra_rows else out


@dataclass(frozen=True)
class TrueModel:
    """The rolling model of a foot's stances at the truth (`true_model`)."""

    probs: tuple[RollingProblem, ...]
    heights: tuple[np.ndarray, ...]  # true ankle heights (m) per stance
    legs: tuple[str, ...]  # per stance
    names: tuple[str, ...]
    basis: RollingBasis
    lay: Layout
    v: np.ndarray


def true_model(items: list[tuple[LegRecord, str]], truth: Truth, noise: Noise, *,
               perframe: bool, lam_scale: float = 1.0, hip: bool = False) -> TrueModel:
    """Return the model of recorded rolling fits sharing one foot, at the truth.

    ``items`` are (record, leg) pairs: one pair is a leg's own foot; several share the foot
    (h(γ) and the body-frame shape), each leg keeping its floor. ``lam_scale`` multiplies the
    stage's roughness weights (0: no roughness prior). With ``hip`` the hip is one more point
    of the rigid body (the generator's straight stance leg is rigid with its foot, γ = θ:
    the paper's biped, not a walker's ankle joint), seen with the body points' noise.
    """
    probs, heights, legs = [], [], []
    shape = None
    names = items[0][0].names + (("hip",) if hip else ())
    for rec, leg in items:
        for prob, t, seen in zip(rec.probs, rec.t_s, rec.present, strict=True):
            pts, gamma = true_points(truth, leg, t, names)
            present = np.column_stack([seen, np.ones(len(t), dtype=bool)]) if hip else seen
            p = _design_problem(prob, pts, present, gamma, noise=noise, names=names,
                                perframe=perframe)
            probs.append(RollingProblem(**{**p.__dict__, "lam": p.lam * lam_scale}))
            heights.append(pts[:, 0, 1])
            legs.append(leg)
            shape = _body_shape(pts, gamma) if shape is None else shape
    gam = np.concatenate([p.gamma_design @ p.gamma_coef for p in probs])
    basis = rolling_basis(float(gam.min()), float(gam.max()), _N_HATS, 0.1)
    lay = Layout(basis.n_coef, len(names), tuple(p.gamma_design.shape[1] for p in probs))
    v = _start(probs, basis, lay, np.asarray(shape))
    return TrueModel(tuple(probs), tuple(heights), tuple(legs), names, basis, lay, v)


def _heights(m: TrueModel, v: np.ndarray) -> list[np.ndarray]:
    """Return the model's heights above each stance's rolling line, h(γ(t)) (m), at ``v``."""
    return [predict(v, p, s, m.basis, m.lay)[0][:, 1] - m.lay.stance(v, s)[2]
            for s, p in enumerate(m.probs)]


def model_bound(m: TrueModel) -> FootBound:
    """Return the height bound of a model at the truth: gᵀ F⁻¹ g per sample, per stance mean."""
    jac = _floor_columns(jacobian(m.v, m.probs, m.basis, m.lay, PRIORS), list(m.probs),
                         list(m.legs), m.lay)
    keep = np.ones(jac.shape[1], dtype=bool)
    keep[2:m.lay.nc] = m.v[2:m.lay.nc] > _ACTIVE_M
    with threadpool_limits(1):
        cov = np.linalg.pinv(jac[:, keep].T @ jac[:, keep], rcond=1e-13, hermitian=True)
    pad = jac.shape[1] - m.lay.size
    grads = [np.pad(g, ((0, 0), (0, pad)))[:, keep]
             for g in _height_gradients(m.v, list(m.probs), m.basis, m.lay)]
    sample = tuple(np.einsum("ij,jk,ik->i", g, cov, g) for g in grads)
    offset = tuple(float(g.mean(axis=0) @ cov @ g.mean(axis=0)) for g in grads)
    bias = tuple(h - y for h, y in zip(_heights(m, m.v), m.heights, strict=True))
    return FootBound(sample, offset, bias)


def monte_carlo(m: TrueModel, noise: Noise, replicates: int, seed: int = 0) -> float:
    """RMS height error (m) of the model's least-squares fit to Gaussian-noised true points.

    A check of `model_bound` (one leg: the fit has one floor): the points get independent
    Gaussian noise of the keypoints' SDs, the model (its priors, ρ ≥ 0) is fitted from the
    truth by linear least squares, and the heights h(γ̂) are compared with the true heights.
    """
    rng = np.random.default_rng(seed)
    sd = np.array([1.0 / np.sqrt(noise.information(n)) for n in m.names])
    lower = np.full(m.lay.size, -np.inf)
    lower[2:m.lay.nc] = 0.0
    sq = []
    for _ in range(replicates):
        noisy = tuple(RollingProblem(**{**p.__dict__, "points": p.points + rng.normal(
            0.0, 1.0, p.points.shape) * sd[None, :, None]}) for p in m.probs)
        with threadpool_limits(1):
            v = least_squares(residuals, np.maximum(m.v, lower), jac=jacobian, x_scale="jac",
                              bounds=(lower, np.inf), args=(noisy, m.basis, m.lay, PRIORS)).x
        sq.append(np.concatenate([(h - y) ** 2 for h, y in
                                  zip(_heights(m, v), m.heights, strict=True)]))
    return float(np.sqrt(np.mean(sq)))
