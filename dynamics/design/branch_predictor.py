"""The next point of a branch over the slope: a tangent predictor and an extrapolated DG.

Natural-parameter continuation of a fixed point z*(s) of the gait map G(z; s) over the slope s
(:mod:`dynamics.design.slope_map`) corrects each prediction by Newton's method. How many
corrections it takes depends on two things, both set here:

* the prediction. Differentiating z* = G(z*; s) gives the tangent

      dz*/ds = (I − DG)⁻¹ ∂G/∂s,

  with DG the exact Jacobian the row's multipliers come from (it is the monodromy at z*) and
  ∂G/∂s one forward difference in the slope, (G(z*; s + δ) − z*) / δ: one plain map call.
  The prediction from the last point z₁ at s₁ is z₁ + t₁ h (h = s − s₁) plus, when an earlier
  point z₀ at s₀ is known, the quadratic term c h² with c fitted so the parabola passes through
  z₀: error O(h³) instead of the secant's O(h²) (and a first step that is not a constant);
* Newton's Jacobian: the last two points' DG extrapolated linearly to s, DG₁ + (DG₁ − DG₀)
  h / (s₁ − s₀) (error O(h²) instead of the neighbour's O(h)); Newton's rate of convergence is
  that error times ‖(I − DG)⁻¹‖.

Without a tangent (the period-2 branch, whose G∘G tangent would cost two more steps; a failed
difference; I − DG singular at a fold) the prediction is the parabola through the last three
points (the secant through two, a constant from one): no map call, error O(h³). Both the parabola
and the DG's trend are used near the trail only (:data:`NEAR`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from dynamics.analysis.newton import FloatArray
from dynamics.analysis.section import Section

TANGENT_STEP_DEG = 0.01
"""δ of the slope difference ∂G/∂s (deg). Its truncation ½ G_ss δ is not small on the fitted feet:
the tangent errs by 0.013 scaled per degree at −4° on the bundled example's foot (a central
difference: 3e-5), so a smooth row's prediction is 5e-3 off at 0.25° — but Newton still takes its
two corrections from a prediction 1e-4 off (its starting DG's error limits it), and a central
difference costs a step a row: measured, not taken (ARCHITECTURE, "The slope map's rows: one
step where two were")."""


NEAR = 1.5
"""The higher-order terms (the parabola, the DG's trend) are used only for a target within this
many of the trail's last spacings: across a gap in the branch (the period-2 branch resumes past a
stable stretch of the period-1 gait) the secant and the last DG as they are (measured on the older
example's foot: a parabola extrapolated over three spacings lost the orbit the secant found)."""


@dataclass(frozen=True)
class BranchPoint:
    """A solved point of a branch over the slope.

    Attributes
    ----------
    slope_deg : float
        Where (deg).
    state : ndarray, shape (12,)
        The fixed point (only its free coordinates are predicted).
    jacobian : ndarray, shape (n, n), or None
        DG at it on the free coordinates (the multipliers' matrix).
    tangent : ndarray, shape (12,), or None
        d state / d slope_deg on the free coordinates (zeros elsewhere).
    """

    slope_deg: float
    state: FloatArray
    jacobian: FloatArray | None = None
    tangent: FloatArray | None = None


def slope_tangent(section: Section, state: FloatArray, jacobian: FloatArray | None
                  ) -> tuple[FloatArray | None, int]:
    """Return dz*/ds (12,) per degree at the fixed point ``state`` of ``section``, and calls.

    ``jacobian`` is DG at ``state`` on the free coordinates. None (0 or 1 calls) when DG is
    unknown, the step at s + δ fails, or I − DG is singular (a fold: no tangent in s).
    """
    if jacobian is None:
        return None, 0
    walker = dataclasses.replace(
        section.walker, slope_rad=section.walker.slope_rad + math.radians(TANGENT_STEP_DEG))
    z = section.restrict(state)
    moved = Section(walker, section.foot, section.rtol)(z)
    if moved is None:
        return None, 1
    a = np.eye(z.size) - np.asarray(jacobian, dtype=float)
    if np.linalg.cond(a) > 1e12:
        return None, 1
    out = np.zeros(12)
    out[list(section.free)] = np.linalg.solve(a, (moved - z) / TANGENT_STEP_DEG)
    return out, 1


def predict_state(trail: Sequence[BranchPoint], slope_deg: float, points: int = 3
                  ) -> FloatArray:
    """Predicted fixed point (12,) at ``slope_deg`` from the trail's last points (module doc).

    ``points``: without a tangent, the polynomial through up to this many last points where
    their spacings are even (4, a cubic: the period-2 rows), else the parabola through three.
    """
    last = trail[-1]
    h = slope_deg - last.slope_deg
    near = _near(trail, slope_deg)
    if last.tangent is None:
        if points >= 4 and len(trail) >= 4 and near and _even(trail[:-1]) and _even(trail):
            return _extrapolated(trail[-4:], slope_deg)
        return _extrapolated(trail[-3:] if near else trail[-2:], slope_deg)
    guess = last.state + last.tangent * h
    if len(trail) >= 2 and near:
        prev = trail[-2]
        d = prev.slope_deg - last.slope_deg
        c = (prev.state - last.state - last.tangent * d) / (d * d)
        guess = guess + c * h * h
    return guess


def predict_jacobian(trail: Sequence[BranchPoint], slope_deg: float, points: int = 2
                     ) -> FloatArray | None:
    """Newton's starting DG at ``slope_deg``: the last ``points`` DGs extrapolated (or the last).

    ``points`` 2: linear (the period-1 rows); 3: the parabola through the last three DGs
    where the trail's last spacings are even (:func:`_even`; the period-2 rows, whose Newton on
    G∘G otherwise stalls at the linear trend's O(h²) error: 3 iterations a row instead of 2 on
    the bundled example's foot), else linear.
    """
    last = trail[-1]
    if last.jacobian is None:
        return None
    if len(trail) < 2 or trail[-2].jacobian is None or not _near(trail, slope_deg):
        return last.jacobian.copy()
    if points >= 3 and len(trail) >= 3 and trail[-3].jacobian is not None and _even(trail):
        return _polynomial([p.slope_deg for p in trail[-3:]],
                           [np.asarray(p.jacobian, dtype=float) for p in trail[-3:]], slope_deg)
    prev = trail[-2]
    prev_jac = np.asarray(prev.jacobian, dtype=float)
    rate = (last.jacobian - prev_jac) / (last.slope_deg - prev.slope_deg)
    return np.asarray(last.jacobian + rate * (slope_deg - last.slope_deg), dtype=float)


def predict_lagged_jacobian(trail: Sequence[BranchPoint], slope_deg: float, points: int = 4
                            ) -> FloatArray | None:
    """Newton's starting DG at ``slope_deg`` when the trail's last point has none yet.

    The period-2 rows' checks of the last orbit (its D(G∘G) among them) run beside the next
    orbit's Newton (:mod:`dynamics.design.period_two_rows`): the DG then comes from the points
    before the last, the polynomial through up to ``points`` of their last DGs (the cubic
    through four, else the parabola through three, where the spacings among them and to the
    last point are even and ``slope_deg`` is near: two spacings from the newest DG), else the
    newest DG as it is. Measured on the period-2 rows of the pipeline's fitted feet (−4.25° …
    −6°): Newton on G∘G took 50 map calls from the current rows' parabola, 62 from the
    lagged parabola, 50 from the lagged cubic (the bundled example; `human_foot`: 54, 64, 58).
    :func:`predict_jacobian` when the last point has its DG.
    """
    if trail[-1].jacobian is not None or len(trail) < 2:
        return predict_jacobian(trail, slope_deg, min(points, 3))
    head = trail[:-1]
    if head[-1].jacobian is None:
        return None
    near = _near(trail, slope_deg) and len(head) >= 3 and _even(head) and _even(trail)
    for n in range(min(points, 4), 2, -1):
        last = head[-n:]
        if near and len(head) >= n and all(p.jacobian is not None for p in last) and (
                n < 4 or _even(head[:-1])):
            return _polynomial([p.slope_deg for p in last],
                               [np.asarray(p.jacobian, dtype=float) for p in last], slope_deg)
    return np.array(head[-1].jacobian, dtype=float)


def latest_jacobian(trail: Sequence[BranchPoint]) -> FloatArray | None:
    """Return the newest DG of the trail (None when no point has one)."""
    return next((p.jacobian for p in reversed(trail) if p.jacobian is not None), None)


def _even(trail: Sequence[BranchPoint]) -> bool:
    """Whether the trail's last two spacings agree within :data:`NEAR` (no gap among them)."""
    a = abs(trail[-1].slope_deg - trail[-2].slope_deg)
    b = abs(trail[-2].slope_deg - trail[-3].slope_deg)
    return 0.0 < min(a, b) and max(a, b) <= NEAR * min(a, b)


def _near(trail: Sequence[BranchPoint], slope_deg: float) -> bool:
    """Whether ``slope_deg`` lies within the trail's last spacing (times :data:`NEAR`)."""
    if len(trail) < 2:
        return False
    spacing = abs(trail[-1].slope_deg - trail[-2].slope_deg)
    return abs(slope_deg - trail[-1].slope_deg) <= NEAR * spacing


def _extrapolated(points: Sequence[BranchPoint], slope_deg: float) -> FloatArray:
    """Return the polynomial through the points' states (constant, secant, parabola) at s."""
    return _polynomial([p.slope_deg for p in points], [p.state for p in points], slope_deg)


def _polynomial(slopes: Sequence[float], values: Sequence[FloatArray], slope_deg: float
                ) -> FloatArray:
    """Lagrange's polynomial through (slope, value) pairs, evaluated at ``slope_deg``."""
    out = np.zeros_like(values[-1])
    for i, (si, vi) in enumerate(zip(slopes, values, strict=True)):
        weight = 1.0
        for j, sj in enumerate(slopes):
            if j != i:
                weight *= (slope_deg - sj) / (si - sj)
        out = out + weight * vi
    return out
