"""Sagittal kinematics of a synthetic walker whose feet roll without slip, with knees.

Like the paper's biped (DESIGN §2–3) each stance foot is rigid with the hip–ankle line of its
leg: the foot angle is the leg angle, γ = θ, and the ankle follows the rolling profile
(Eqs. 7–12). Unlike it, the leg has a knee: thigh and shank keep their lengths and the hip–ankle
distance ℓ = √(t² + s² + 2ts cos κ) shortens as the knee flexes by κ.

Stance k (k = −1, 0, 1, …) is on leg ``k % 2`` and starts at its heel strike t = kT (T: step
time); it lasts T + D (D: double support). Over its single support [kT + D, (k+1)T] it
*governs* the hip: θ rises linearly from θ_start to θ_end, the knee flexion follows a prescribed
curve (``knee_strike`` → ``knee_mid`` at mid-step → ``knee_end``) and hip = A + ℓ (sin θ, cos θ);
θ_end makes this hip continuous at the next heel strike. In double support the hip blends the
two legs' prescriptions with a C² smoothstep (so its velocity never jumps) and each foot's θ is
the root of the leg-line condition (the hip lies on the foot's leg line), its ℓ the hip–ankle
distance, so both knees follow from the geometry. The swing is a quintic Hermite curve in
(leg-line angle ψ, knee flexion κ, foot angle γ), A = hip + ℓ(κ)(sin ψ, −cos ψ), matching
position, velocity and acceleration at toe-off and at the next heel strike (reached with a
downward contact speed, the impact), plus a bump that flexes the knee to ``knee_swing``.

With D = 0 (the default: the paper's straight-legged biped, instantaneous double support) the
hip is the governing leg's at every instant and its velocity turns at each heel strike; the
swing is then, unless ``Motion.ground_swing`` is False, the original generator's: a quintic in
the ground frame plus a clearance bump, the knee straight where the ankle is out of reach.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import brentq

from keypoints.errors import ParameterError
from keypoints.synthetic.curves import (
    Ends,
    derivatives,
    quintic,
    saturate,
    smoothstep,
    swing_bump,
)
from keypoints.synthetic.motion import Motion
from keypoints.synthetic.rolling import roll


@dataclass(frozen=True, kw_only=True)
class GaitSpec:
    """A synthetic gait.

    Parameters
    ----------
    foot : footdesign.FootProfile or ndarray, shape (n, 2)
        The foot, or its convex profile in CS-2, heel → toe (dense).
    leg_length_m : float
        Thigh + shank: the hip–ankle length with the knee straight.
    theta_start_rad : float
        Leg (= foot) angle at heel strike, negative.
    step_s : float
        Step time T: heel strike to the other leg's heel strike.
    motion : Motion
        Knees, double support, impact.
    keypoint_offsets_m : ((float, float),) * 3 or None
        Where the heel, big toe and small toe keypoints sit in the foot
        (`foot.foot_keypoints_cs2`); None: `foot.KEYPOINT_OFFSETS_M`.
    """

    foot: Any
    leg_length_m: float = 0.98
    theta_start_rad: float = -0.3
    step_s: float = 0.6
    motion: Motion = Motion()
    keypoint_offsets_m: tuple[tuple[float, float], ...] | None = None

    def __post_init__(self) -> None:
        """Check the ranges."""
        if not (self.leg_length_m > 0 and self.step_s > 0):
            raise ParameterError("GaitSpec: leg_length_m and step_s must be > 0")
        if not self.motion.double_support_s < self.step_s:
            raise ParameterError("GaitSpec: the double support must be shorter than a step")
        if not -np.pi / 2 < self.theta_start_rad < 0:
            raise ParameterError("GaitSpec: theta_start_rad must be in (-pi/2, 0)")

    @property
    def thigh_m(self) -> float:
        """Thigh length (m)."""
        return self.motion.thigh_fraction * self.leg_length_m

    @property
    def shank_m(self) -> float:
        """Shank length (m)."""
        return self.leg_length_m - self.thigh_m

    def reach_m(self, knee_rad: np.ndarray | float) -> np.ndarray:
        """Hip–ankle distance ℓ (m) at knee flexion κ: √(t² + s² + 2ts cos κ)."""
        t, s = self.thigh_m, self.shank_m
        return np.sqrt(t * t + s * s + 2 * t * s * np.cos(knee_rad))

    def knee_rad(self, reach_m: np.ndarray) -> np.ndarray:
        """Knee flexion κ (rad) at hip–ankle distance ℓ; NaN beyond the straight leg."""
        t, s = self.thigh_m, self.shank_m
        c = (np.asarray(reach_m) ** 2 - t * t - s * s) / (2 * t * s)
        with np.errstate(invalid="ignore"):
            return np.where(c <= 1 + 1e-12, np.arccos(np.clip(c, -1, 1)), np.nan)

    def stance_knee_rad(self, s: np.ndarray) -> np.ndarray:
        """Prescribed stance knee flexion (rad) at step fraction s after heel strike.

        C² smoothsteps from ``knee_strike`` (s = 0) to ``knee_mid`` (s = ``knee_rise``) and from
        there to ``knee_end`` (s = 1); constant beyond.
        """
        m = self.motion
        k0, k1, k2 = np.radians([m.knee_strike_deg, m.knee_mid_deg, m.knee_end_deg])
        s, a = np.asarray(s, dtype=float), m.knee_rise
        rise = smoothstep(np.clip(s / a, 0, 1))
        late = smoothstep(np.clip((s - a) / (1 - a), 0, 1))
        return k0 + (k1 - k0) * rise + (k2 - k1) * late

    def theta_end_rad(self) -> float:
        """Return θ_end > 0 at which the hip height matches the next heel strike's.

        h(θ_end) + ℓ_end cos θ_end = h(θ_start) + ℓ_strike cos θ_start (−θ_start if no root).
        """
        l0, l1 = self.reach_m(np.radians([self.motion.knee_strike_deg,
                                           self.motion.knee_end_deg]))
        h0 = float(roll(self.foot, np.array([self.theta_start_rad])).ankle_y_m[0])
        target = h0 + l0 * np.cos(self.theta_start_rad)

        def gap(theta: float) -> float:
            h = float(roll(self.foot, np.array([theta])).ankle_y_m[0])
            return h + l1 * np.cos(theta) - target

        guess = -self.theta_start_rad
        if abs(gap(guess)) < 1e-12:
            return guess
        grid = np.linspace(1e-3, np.pi / 2 - 1e-3, 400)
        values = np.array([gap(g) for g in grid])
        cross = np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:]))
        if cross.size == 0:
            raise ParameterError("GaitSpec: no toe-off angle keeps the hip continuous at heel "
                                 "strike (change theta_start_rad or the knee flexions)")
        i = int(cross[np.argmin(np.abs(grid[cross] - guess))])
        return float(brentq(gap, grid[i], grid[i + 1], xtol=1e-14))


@dataclass(frozen=True)
class LegMotion:
    """One leg's sagittal motion sampled at times ``t_s``.

    Attributes
    ----------
    ankle_m : ndarray, shape (m, 2)
        Ankle (x forward, y up) in the ground frame.
    gamma_rad : ndarray, shape (m,)
        Foot angle (= leg angle θ in stance).
    stance : ndarray of bool, shape (m,)
        Whether the foot is on the ground.
    """

    ankle_m: np.ndarray
    gamma_rad: np.ndarray
    stance: np.ndarray


class Gait:
    """Evaluate a `GaitSpec` at any times (≥ −T)."""

    def __init__(self, spec: GaitSpec) -> None:
        self.spec = spec
        self.theta0 = spec.theta_start_rad
        self.theta_end = spec.theta_end_rad()
        self.rate = (self.theta_end - self.theta0) / spec.step_s
        l0, l1 = spec.reach_m(np.radians([spec.motion.knee_strike_deg,
                                           spec.motion.knee_end_deg]))
        ends = roll(spec.foot, np.array([self.theta0, self.theta_end]))
        self._x0 = float(ends.ankle_x_m[0])
        self.step_m = float(ends.ankle_x_m[1] - ends.ankle_x_m[0]) + (
            l1 * np.sin(self.theta_end) - l0 * np.sin(self.theta0))
        self.theta1 = float(self._stance_state(0, np.array([self.stance_s]))[1][0])

    @property
    def stance_s(self) -> float:
        """Stance duration T + D (s)."""
        return self.spec.step_s + self.spec.motion.double_support_s

    def stance_theta(self, tau_s: np.ndarray) -> np.ndarray:
        """Return the prescribed leg angle at time ``tau_s`` after heel strike."""
        return self.theta0 + self.rate * np.asarray(tau_s, dtype=float)

    def stance_ankle(self, k: np.ndarray | int, theta: np.ndarray) -> np.ndarray:
        """Return the ankle (m, 2) of stance ``k`` at leg angle θ (x = 0 at stance 0's strike)."""
        r = roll(self.spec.foot, theta)
        return np.column_stack([np.asarray(k) * self.step_m + r.ankle_x_m - self._x0,
                                r.ankle_y_m])

    def governed_hip(self, k: np.ndarray | int, t_s: np.ndarray) -> np.ndarray:
        """Return the hip (m, 2) as stance ``k`` prescribes it (extended beyond its step)."""
        t = np.asarray(t_s, dtype=float)
        tau = t - np.broadcast_to(k, t.shape) * self.spec.step_s
        theta = self.stance_theta(tau)
        reach = self.spec.reach_m(self.spec.stance_knee_rad(tau / self.spec.step_s))
        return self.stance_ankle(np.broadcast_to(k, t.shape), theta) + reach[:, None] * \
            np.column_stack([np.sin(theta), np.cos(theta)])

    def hip(self, t_s: np.ndarray) -> np.ndarray:
        """Return the hip (m, 2): the governing leg's, blended over each double support."""
        t = np.asarray(t_s, dtype=float)
        k = np.floor(t / self.spec.step_s).astype(int)
        hip = self.governed_hip(k, t)
        d = self.spec.motion.double_support_s
        if d > 0:
            s = (t - k * self.spec.step_s) / d
            blend = s < 1
            w = smoothstep(s[blend])[:, None]
            hip[blend] = w * hip[blend] + (1 - w) * self.governed_hip(k[blend] - 1, t[blend])
        return hip

    def _solved_theta(self, k: int, t_s: np.ndarray, lo_rad: float, hi_rad: float
                      ) -> np.ndarray:
        """Leg angle of stance k at times ``t_s``: the root of the leg-line condition.

        f(θ) = atan2(hip_x − A_x(θ), hip_y − A_y(θ)) − θ decreases in θ (dA/dθ = (h, h′),
        DESIGN §3), so a Newton iteration from the prescribed angle, safeguarded by bisection
        inside the bracket [lo, hi], converges to machine precision.
        """
        t = np.asarray(t_s, dtype=float)
        hip = self.hip(t)
        lo, hi = np.full(len(t), lo_rad), np.full(len(t), hi_rad)
        theta = np.clip(self.stance_theta(t - k * self.spec.step_s), lo_rad, hi_rad)
        for _ in range(60):
            r = roll(self.spec.foot, theta)
            dx = hip[:, 0] - (k * self.step_m + r.ankle_x_m - self._x0)
            dy = hip[:, 1] - r.ankle_y_m
            f = np.arctan2(dx, dy) - theta
            if np.all(np.abs(f) < 1e-14):
                break
            slope = (dx * r.dh_m - dy * r.ankle_y_m) / (dx * dx + dy * dy) - 1.0
            lo, hi = np.where(f > 0, theta, lo), np.where(f > 0, hi, theta)
            step = theta - f / slope
            theta = np.where((step > lo) & (step < hi), step, 0.5 * (lo + hi))
        return theta

    def _stance_state(self, k: int, tau_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Ankle (m, 2) and foot angle (m,) of stance k at ``tau_s`` ∈ [0, T + D]."""
        tau = np.asarray(tau_s, dtype=float)
        theta = self.stance_theta(tau)
        step, d = self.spec.step_s, self.spec.motion.double_support_s
        t = k * step + tau
        lead, trail = tau < d, tau > step
        if lead.any():
            theta[lead] = self._solved_theta(k, t[lead], self.theta0 - 0.5, self.theta0 + 0.5)
        if trail.any():
            theta[trail] = self._solved_theta(k, t[trail], self.theta_end - 0.2, np.pi / 2)
        return self.stance_ankle(k, theta), theta

    def leg(self, leg: int, t_s: np.ndarray) -> LegMotion:
        """Return the motion of leg 0 or 1 at times ``t_s`` (≥ −T)."""
        step = self.spec.step_s
        t = np.asarray(t_s, dtype=float)
        k = (2 * np.floor((t - leg * step) / (2 * step)) + leg).astype(int)  # last strike
        tau = t - k * step
        stance = tau < self.stance_s
        ankle, gamma = np.empty((len(t), 2)), np.empty(len(t))
        swing = self._straight_swing if self.spec.motion.uses_ground_swing else self._swing
        for kk in np.unique(k):
            on, off = stance & (k == kk), ~stance & (k == kk)
            ankle[on], gamma[on] = self._stance_state(int(kk), tau[on])
            if off.any():
                ankle[off], gamma[off] = swing(int(kk), t[off])
        return LegMotion(ankle_m=ankle, gamma_rad=gamma, stance=stance)

    def _foot_ends(self, k: int, t0_s: float, side: int, lift: tuple[float, float]) -> Ends:
        """Return the ends of (ψ, ℓ, γ) of stance k at t0 from one side (+1 after, −1 before).

        ψ and ℓ are the angle and length of the hip → ankle vector, γ the foot angle; the ankle
        rises by lift[0]·(t − t0) + lift[1]·(t − t0)²/2 more than the rolling foot (the
        heel-strike impact, the toe-off lift).
        """
        step = self.spec.step_s

        def polar(t: np.ndarray) -> np.ndarray:
            ankle, gamma = self._stance_state(k, t - k * step)
            r = ankle - self.hip(t)
            r[:, 1] += lift[0] * (t - t0_s) + 0.5 * lift[1] * (t - t0_s) ** 2
            return np.column_stack([np.arctan2(r[:, 0], -r[:, 1]), np.hypot(*r.T), gamma])

        return derivatives(polar, t0_s, side)

    def _swing(self, k: int, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Swing from the toe-off of stance k to the heel strike of stance k + 2.

        At heel strike the swing leg arrives extending or still (ℓ̇ ≥ 0, ℓ̈ = 0): the loading
        knee flexion after it is an impact, not a continuation. Where the curve would need a
        leg longer than thigh + shank, ℓ saturates smoothly (C²) below it: the knee straightens.
        """
        t_off = k * self.spec.step_s + self.stance_s
        t_on = (k + 2) * self.spec.step_s
        duration = t_on - t_off
        start = self._foot_ends(k, t_off, -1, (0.0, self.spec.motion.toe_lift_m_s2))
        p, v, a = self._foot_ends(k + 2, t_on, +1, (-self.spec.motion.impact_m_s, 0.0))
        v[1], a[1] = max(v[1], 0.0), 0.0
        s = (np.asarray(t_s, dtype=float) - t_off) / duration
        curve = quintic(start, (p, v, a), duration, s)
        peak = float(quintic(start, (p, v, a), duration, np.array([3 / 7]))[0, 1])
        target = float(self.spec.reach_m(np.radians(self.spec.motion.knee_swing_deg)))
        shorten = max(0.0, 1.0 - target / peak)
        reach = saturate(curve[:, 1] * (1 - shorten * swing_bump(s)),
                          max(start[0][1], p[1]), self.spec.leg_length_m)
        psi = curve[:, 0]
        return self.hip(t_s) + reach[:, None] * np.column_stack([np.sin(psi), -np.cos(psi)]), \
            curve[:, 2]

    def _straight_swing(self, k: int, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Swing of the D = 0 gait: ground-frame quintics plus a clearance bump."""
        step = self.spec.step_s
        s = (np.asarray(t_s, dtype=float) - (k + 1) * step) / step

        def ends(kk: int, theta: float) -> Ends:
            tau0 = (theta - self.theta0) / self.rate
            return derivatives(lambda tau: self.stance_ankle(kk, self.stance_theta(tau)),
                                tau0, 0)

        ankle = quintic(ends(k, self.theta_end), ends(k + 2, self.theta0), step, s)
        ankle[:, 1] += self.spec.motion.clearance_m * 64 * s**3 * (1 - s) ** 3
        rate, zero = np.array([self.rate]), np.zeros(1)
        g = quintic((np.array([self.theta_end]), rate, zero),
                     (np.array([self.theta0]), rate, zero), step, s)
        return ankle, g[:, 0]
