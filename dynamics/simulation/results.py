"""What one step and a run of steps return: frozen, validated result dataclasses."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: Failure reasons a step can carry (``StepResult.reason``):
#: ``fell`` — hip below the fall height or a leg past ±π/2; ``flight`` — the stance foot's normal
#: force turned negative in single stance; ``no_heel_strike`` — single stance timed out;
#: ``wrong_foot`` — the swing foot struck behind the stance foot, or in double stance the leading
#: foot unloaded before the trailing one; ``no_toe_off`` — double stance timed out, or (rigid
#: legs) the trailing foot would not leave the ground after the impact; ``timeout`` — the
#: integrator gave up (step size underflow, non-finite state, step budget).
REASONS = ("fell", "flight", "no_heel_strike", "wrong_foot", "no_toe_off", "timeout")


@dataclass(frozen=True)
class Event:
    """A phase transition of a step.

    Attributes
    ----------
    name : str
        ``"heel_strike"`` (state just *before* the impact) or ``"toe_off"``.
    t_s : float
        Time from the start of the step (s).
    state : (12,) ndarray
        The 12-vector at the event, in the step's own leg labels and x frame.
    """

    name: str
    t_s: float
    state: FloatArray

    def __post_init__(self) -> None:
        """Check the state's shape."""
        if np.shape(self.state) != (12,):
            raise ValueError("Event.state must be a 12-vector")


@dataclass(frozen=True)
class EnergyAudit:
    """Energy balance of one step (J): released = stored change + damper + impact + residual.

    Attributes
    ----------
    released_j : float
        Gravitational potential energy released over the step.
    stored_change_j : float
        Change of kinetic plus spring energy over the step (0 on a limit cycle).
    damper_j : float
        Energy dissipated by the leg dampers (∫ b L̇² dt over both legs).
    impact_j : float
        Kinetic energy lost in the heel-strike impact.
    residual_j : float
        released − stored change − damper − impact: the integration error of the balance.
    """

    released_j: float
    stored_change_j: float
    damper_j: float
    impact_j: float
    residual_j: float


@dataclass(frozen=True)
class History:
    """Time histories of one or more steps (only with ``record=True``).

    Attributes
    ----------
    t_s : (n,) ndarray
        Time (s), non-decreasing (an impact appears as two samples at the same time).
    q, qdot : (n, 6) ndarray
        Coordinates and rates (Eq. 1) in the labels of each sample's step; x along the slope
        from the first step's stance ankle.
    phase : (n,) ndarray of str
        ``"ssp"`` or ``"dsp"``.
    force_n : (n, 2, 2) ndarray
        Ground reaction per *physical* foot [foot 0/1][tangential, normal] in CS-1 (N),
        0 while that foot is off the ground (Eq. 3: λ).
    stance_foot : (n,) ndarray of int
        The physical foot (0 or 1) that is leg 1 (angle θ) at each sample.
    """

    t_s: FloatArray
    q: FloatArray
    qdot: FloatArray
    phase: NDArray[np.str_]
    force_n: FloatArray
    stance_foot: NDArray[np.int_]

    def __post_init__(self) -> None:
        """Check that the arrays agree in length and shape."""
        n = len(self.t_s)
        shapes = {"q": (n, 6), "qdot": (n, 6), "phase": (n,), "force_n": (n, 2, 2),
                  "stance_foot": (n,)}
        for name, shape in shapes.items():
            if np.shape(getattr(self, name)) != shape:
                raise ValueError(f"History.{name} must have shape {shape}")

    @property
    def first_stance_foot(self) -> int:
        """The physical foot that is the stance foot at the start (0 or 1)."""
        return int(self.stance_foot[0]) if len(self.stance_foot) else 0

    @staticmethod
    def concatenate(parts: list[History]) -> History:
        """Join histories of consecutive steps."""
        return History(*(np.concatenate([getattr(p, f) for p in parts]) for f in
                         ("t_s", "q", "qdot", "phase", "force_n", "stance_foot")))


@dataclass(frozen=True)
class StepResult:
    """One step of the gait map G (Eq. 23): start of single stance to the next one.

    Attributes
    ----------
    ok : bool
        Whether the step completed (heel strike, then toe-off).
    reason : str or None
        Failure reason (one of :data:`REASONS`) when not ok.
    next_state : (12,) ndarray
        State at the start of the next single stance, legs relabelled, x_A1 = 0; NaN when not ok.
    events : tuple of Event
        Heel strike and toe-off reached (possibly only some of them on a failure).
    step_length_m : float
        Advance of the stance ankle along the slope over the step (m); NaN when not ok.
    step_period_s : float
        Duration of the step (s); NaN when not ok.
    energy : EnergyAudit or None
        None when not ok.
    max_constraint_residual_m : float
        Largest |c| (Eqs. 13, 19) at the checked states (m).
    heel_strike_state : (12,) ndarray
        Just after the impact, *relabelled* (leg 1 = the leading leg that just struck), x of its
        ankle 0: absolute leg angles/rates from the slope normal. NaN if no heel strike.
    event_residuals : tuple of float
        |clearance| at heel strike (m) and |F_N| of the trailing foot at toe-off (N).
    impulse_n_s : (4,) ndarray
        Impact impulses [trailing T, N, leading T, N] (N s); NaN if no heel strike.
    n_rhs : int
        Right-hand-side evaluations used.
    history : History or None
        Only with ``record=True``.
    jacobian : (12, m) ndarray or None
        Only with ``jacobian=True`` and ok: ∂next_state/∂state[free] over the m free
        coordinates (``free_indices``): variational equations and event corrections
        (:mod:`dynamics.simulation.monodromy`). NaN where an event grazes. With
        ``gait_map(..., directions=V)`` it is that Jacobian times V, (12, k).
    """

    ok: bool
    reason: str | None
    next_state: FloatArray
    events: tuple[Event, ...]
    step_length_m: float
    step_period_s: float
    energy: EnergyAudit | None
    max_constraint_residual_m: float
    heel_strike_state: FloatArray
    event_residuals: tuple[float, float]
    impulse_n_s: FloatArray
    n_rhs: int
    history: History | None = None
    jacobian: FloatArray | None = None

    def __post_init__(self) -> None:
        """Check the reason and shapes."""
        if self.jacobian is not None and (np.ndim(self.jacobian) != 2
                                          or np.shape(self.jacobian)[0] != 12):
            raise ValueError("StepResult.jacobian must be (12, m)")
        if self.ok == (self.reason is not None):
            raise ValueError("StepResult: reason must be None exactly when ok")
        if self.reason is not None and self.reason not in REASONS:
            raise ValueError(f"StepResult.reason must be one of {REASONS}")
        if np.shape(self.next_state) != (12,) or np.shape(self.heel_strike_state) != (12,):
            raise ValueError("StepResult states must be 12-vectors")
