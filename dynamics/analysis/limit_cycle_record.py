"""The period-1 gait record: :class:`LimitCycle` and the heel-strike angles it reports.

The result of :func:`dynamics.analysis.limit_cycle.find_limit_cycle` and
:func:`~dynamics.analysis.limit_cycle.continue_limit_cycle` (both re-export it): the fixed
point of G (Eq. 23), its Floquet multipliers and gait numbers, or the record of a failed search.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from dynamics.analysis.deferred_jacobian import DeferredJacobian
from dynamics.analysis.floquet import FloquetMultipliers
from dynamics.analysis.newton import FloatArray
from dynamics.model.state import PSI, STATE_NAMES, THETA
from dynamics.simulation.step import StepResult

HEEL_STRIKE_KEYS = ("stance_angle_rad", "stance_rate_rad_s", "swing_angle_rad",
                    "swing_rate_rad_s")


@dataclass(frozen=True)
class LimitCycle:
    """A period-1 gait (or the record of a failed search).

    Attributes
    ----------
    found : bool
        Whether a plausible fixed point was found.
    reason : str
        Why not (empty when found).
    state : ndarray, shape (12,)
        The fixed point at the start of single stance (DESIGN §7 order); NaN when not found.
    multipliers : FloquetMultipliers
        Nontrivial multipliers and structural zeros of DG on the free coordinates.
    step_length_m, step_period_s, speed_m_s : float
        Of the fixed-point step (NaN when not found).
    heel_strike : dict of str to float
        Just after the impact, in the labels of the next step: the leg that has just struck is
        the stance leg (angle θ: positive when the hip is ahead of its ankle), the trailing leg
        the swing leg (angle ψ), both from the slope normal (Fig. 1).
    iterations, map_calls : int
        Newton iterations and map evaluations spent (Jacobians included).
    attempts : tuple of str
        What the search tried, in order.
    fd_step : float
        Relative central-difference step of the Floquet Jacobian (NaN with the exact one).
    seconds : float
        Wall time of the search.
    strategy : str
        Which part of the search found the gait: ``"guess"``, ``"warm start"``, ``"direct
        search"``, ``"slope continuation from … deg"``, ``"foot-morph continuation from the
        reference circle (…)"``, ``"parameter continuation"`` (empty when not found).
    residual : float
        Newton's final scaled residual max |G(z) − z| / scale (NaN when not found).
    noise : float
        The map's measured noise floor at the fixed point, in the same units (NaN when Newton
        converged below ``tol`` without measuring it): the residual is within ``noise_factor``
        of it, and the fixed point is as accurate as the computed map allows.
    jacobian_calls : int
        Of ``map_calls``, the steps that also integrated the variational equations (DG).
    jacobian : str
        How DG was computed: ``"exact"`` or ``"fd"`` (:attr:`SearchSettings.jacobian`).
    step : StepResult or None
        The recorded step from ``state`` (stance foot 0) that the plausibility check took, when
        known (in memory only: the slope map's friction ratio starts from it); with tangent
        ``floquet_directions`` the recorded step that also gave DG.
    completion : DeferredJacobian or None
        With ``find_limit_cycle(..., defer_jacobian=True)``: DG at ``state``, computed when
        first called (``multipliers.matrix`` is None then; its map calls are not in
        ``map_calls``: `DeferredJacobian.claim`).
    """

    found: bool
    reason: str
    state: FloatArray
    multipliers: FloquetMultipliers = field(default_factory=FloquetMultipliers.none)
    step_length_m: float = math.nan
    step_period_s: float = math.nan
    speed_m_s: float = math.nan
    heel_strike: dict[str, float] = field(default_factory=dict)
    iterations: int = 0
    map_calls: int = 0
    attempts: tuple[str, ...] = ()
    fd_step: float = math.nan
    seconds: float = 0.0
    strategy: str = ""
    residual: float = math.nan
    noise: float = math.nan
    jacobian_calls: int = 0
    jacobian: str = ""
    step: StepResult | None = field(default=None, compare=False, repr=False)
    completion: DeferredJacobian | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        if self.state.shape != (12,):
            raise ValueError("LimitCycle.state must be a 12-vector")
        if self.found == bool(self.reason):
            raise ValueError("LimitCycle: a reason exactly when not found")

    @property
    def stable(self) -> bool:
        """Found, and all nontrivial multipliers strictly inside the unit circle."""
        return self.found and self.multipliers.stable

    @property
    def max_abs_multiplier(self) -> float:
        """Largest nontrivial |λ| (NaN when not found)."""
        return self.multipliers.max_abs if self.found else math.nan

    @property
    def named_state(self) -> dict[str, float]:
        """The fixed point keyed by DESIGN §7 names."""
        return dict(zip(STATE_NAMES, (float(v) for v in self.state), strict=True))



def heel_strike_angles(state: FloatArray) -> dict[str, float]:
    """Leg angles and rates just after the impact (see :class:`LimitCycle`).

    Parameters
    ----------
    state : ndarray, shape (12,)
        ``StepResult.heel_strike_state``: just after the impact, relabelled (leg 1 is the
        leading leg that has just struck).

    Returns
    -------
    dict
        ``stance_angle_rad = θ``, ``stance_rate_rad_s = θ̇``, ``swing_angle_rad = ψ``,
        ``swing_rate_rad_s = ψ̇`` (rad, rad/s, from the slope normal).
    """
    s = np.asarray(state, dtype=float)
    values = (s[THETA], s[6 + THETA], s[PSI], s[6 + PSI])
    return dict(zip(HEEL_STRIKE_KEYS, (float(v) for v in values), strict=True))
