"""The gait map G (Eqs. 21–23): single stance, heel strike, double stance, toe-off, relabel.

``gait_map`` takes the state at the start of single stance. Only its independent components
are used — θ, L1, ψ, L2 and their rates (θ, ψ, θ̇, ψ̇ for rigid legs; see
:func:`free_indices`) plus x_A1 as the starting x; y_A1 and the ankle rates are recomputed
from the rolling constraint, so the map is defined on the constraint manifold.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dynamics.model.constraints import foot_arrays, position_residual_k, support4
from dynamics.model.equations import energy_k
from dynamics.model.models import RigidWalker, Walker, body_vector
from dynamics.model.phases import DSP, SSP, phase_map
from dynamics.model.state import as_state
from dynamics.simulation import integrator as itg
from dynamics.simulation.impact import ImpactResult, heel_strike_impact, relabel, swing_ankle_x_m
from dynamics.simulation.monodromy import (
    directional_jacobian,
    extended,
    saltation,
    split,
    start_sensitivity,
)
from dynamics.simulation.recording import history_from_record
from dynamics.simulation.results import EnergyAudit, Event, History, StepResult
from dynamics.simulation.variational import CENTRAL, NE

FloatArray = NDArray[np.float64]

_SSP_FAIL = {itg.ST_TIMEOUT: "no_heel_strike", itg.ST_FAILED: "timeout"}
_SSP_EVENT = {1: "flight", 2: "fell"}
_DSP_EVENT = {1: "wrong_foot", 2: "fell"}
_DSP_FAIL = {itg.ST_TIMEOUT: "no_toe_off", itg.ST_FAILED: "timeout"}
#: Samples kept per phase when recording.
RECORD_CAPACITY = 20_000


def free_indices(walker: Walker) -> NDArray[np.intp]:
    """Return the indices of the 12-vector that ``gait_map`` depends on (besides x).

    (θ, L1, ψ, L2, θ̇, L̇1, ψ̇, L̇2) for compliant legs, (θ, ψ, θ̇, ψ̇) for rigid legs.
    """
    if isinstance(walker, RigidWalker):
        return np.array([2, 4, 8, 10])
    return np.array([2, 3, 4, 5, 8, 9, 10, 11])


@dataclass(frozen=True)
class _Setup:
    """Everything the kernels need for one walker and foot."""

    par: FloatArray
    fh: FloatArray
    fc: FloatArray
    tol: tuple[float, float]
    t_max_s: float
    fall_height_m: float
    record: bool
    foot_id: int
    rigid: bool
    sensitivity_rtol: float
    forward_step: float


@dataclass
class _Acc:
    """What a step accumulates on its way (mutable, private)."""

    events: list[Event] = field(default_factory=list)
    hist: list[History] = field(default_factory=list)
    nfev: int = 0
    residual_m: float = 0.0
    hs_state: FloatArray = field(default_factory=lambda: np.full(12, np.nan))
    impact: ImpactResult | None = None
    clearance_m: float = math.nan
    sens: FloatArray | None = None
    jacobian: FloatArray | None = None


def _directions(directions: ArrayLike, m: int) -> FloatArray:
    """Return the (m, k) direction matrix of ``gait_map``, checked (ValueError: a bad shape)."""
    v = np.asarray(directions, dtype=float)
    if v.ndim != 2 or v.shape[0] != m or v.shape[1] == 0 or not np.all(np.isfinite(v)):
        raise ValueError(f"gait_map: directions must be a finite ({m}, k) array, k >= 1; "
                         f"got shape {v.shape}")
    return v


def _setup(walker: Walker, foot: Any, rtol: float, atol: float | None,
           options: dict[str, Any]) -> _Setup:
    """Pack the walker and foot and fill the defaults of the tolerances and limits."""
    par = body_vector(walker)
    fh, fc = foot_arrays(foot)
    length, g = walker.leg_length_m, walker.gravity_m_s2
    t_max = options.get("max_step_time_s") or 20.0 * math.sqrt(length / g)
    fall = options.get("fall_height_m") or 0.5 * length
    tol = (rtol, rtol if atol is None else atol)
    return _Setup(par, fh, fc, tol, float(t_max), float(fall), bool(options.get("record")),
                  int(options.get("stance_foot", 0)), isinstance(walker, RigidWalker),
                  float(options.get("sensitivity_rtol") or rtol),
                  float(options.get("forward_step") or CENTRAL))


def _y_from_state(x: FloatArray, rigid: bool, length: float) -> FloatArray:
    """Return the kernels' 9-state of a 12-vector (leg lengths pinned for rigid legs)."""
    y = np.array([x[2], x[3], x[4], x[5], x[8], x[9], x[10], x[11], 0.0])
    if rigid:
        y[1], y[3], y[5], y[7] = length, length, 0.0, 0.0
    return y


def _full(s: _Setup, phase: int, ctl: FloatArray, y: FloatArray) -> FloatArray:
    """Return the 12-vector (q, q̇) of a kernel state."""
    q, qd, _, _ = phase_map(phase, (s.par, s.fh, s.fc, ctl), y)
    return np.concatenate([q, qd])


def _run(s: _Setup, phase: int, ctl: FloatArray, start: tuple[FloatArray, float], acc: _Acc
         ) -> tuple[int, int, float, FloatArray, FloatArray]:
    """Integrate one phase from (y, t0); returns status, event, t, y, λ (records into acc)."""
    y, t0 = start
    rec = np.empty((RECORD_CAPACITY if s.record else 0, itg.REC_COLS))
    h0 = 1e-3 * math.sqrt(s.par[10] / abs(s.par[8]))
    sens = acc.sens if acc.sens is not None else np.empty((NE, 0))
    st, ev, t, yend, lam, nrec, nfev, sens = itg.integrate(
        phase, (s.par, s.fh, s.fc, ctl), y,
        (t0, t0 + s.t_max_s, s.tol[0], s.tol[1], h0, s.sensitivity_rtol, s.forward_step),
        (rec, sens))
    acc.nfev += int(nfev)
    if acc.sens is not None:
        acc.sens = saltation(phase, (s.par, s.fh, s.fc, ctl), yend, sens, int(ev)) if (
            st == itg.ST_EVENT and ev == 0) else sens
    if s.record:
        acc.hist.append(history_from_record(s, phase, ctl, rec[:nrec], s.foot_id))
    return int(st), int(ev), float(t), yend, lam.copy()


def _constraint_max(s: _Setup, state: FloatArray, ctl: FloatArray, contacts: int) -> float:
    """Largest |c| of Eq. 13 (and Eq. 19) at a state (m)."""
    return float(position_residual_k(s.fh, s.fc, state, ctl, contacts))


def _fail(s: _Setup, reason: str, acc: _Acc) -> StepResult:
    """Return a failed step's result."""
    return StepResult(False, reason, np.full(12, np.nan), tuple(acc.events), math.nan,
                      math.nan, None, acc.residual_m, acc.hs_state, (acc.clearance_m, math.nan),
                      np.full(4, np.nan), acc.nfev,
                      History.concatenate(acc.hist) if s.record and acc.hist else None)


def gait_map(walker: Walker, foot: Any, state: ArrayLike, *, rtol: float = 1e-8,
             atol: float | None = None, record: bool = False, stance_foot: int = 0,
             max_step_time_s: float | None = None, fall_height_m: float | None = None,
             jacobian: bool = False, directions: ArrayLike | None = None,
             sensitivity_rtol: float | None = None, forward_step: float | None = None
             ) -> StepResult:
    """One step of the gait map G (Eqs. 21–23), failures as results.

    Parameters
    ----------
    walker : CompliantBiped or RigidWalker
    foot : footdesign.FootProfile
        Both feet have this shape (a point foot for the classic walkers).
    state : (12,) array_like or GaitState
        State at the start of single stance (DESIGN §7 order).
    rtol, atol : float
        Integrator tolerances (atol defaults to rtol: the state is O(0.01–1) in SI units).
    record : bool
        Keep the time histories (``StepResult.history``).
    stance_foot : int
        Which physical foot (0/1) is the stance foot, for ``History.force_n``.
    max_step_time_s, fall_height_m : float, optional
        Each phase's time-out (s; default 20 √(L/g)); fallen when the hip is below (m; L/2).
    jacobian : bool
        Also return ``StepResult.jacobian`` = ∂next_state/∂state[free] (12, m): variational
        equations along the phases, saltation at heel strike and toe-off
        (:mod:`dynamics.simulation.monodromy`); the step control also bounds their error (the
        state agrees with the plain step's to the tolerance, not bit for bit); ≈ 14× its cost.
    directions : (m, k) array_like, optional
        With ``jacobian``: only the k directions V of the free coordinates, ``jacobian`` =
        ∂next_state/∂state[free] · V (12, k) at ≈ (k + 1) / (m + 1) of the cost, their error
        alone controlled (multipliers on an invariant subspace: `monodromy`).
    sensitivity_rtol : float, optional
        With ``jacobian``: the rtol of the sensitivities' error control (default ``rtol``).
    forward_step : float, optional
        With ``jacobian``: Df·S by forward differences at ε‖T‖∞ = this step (one right-hand
        side a direction instead of two: `dynamics.simulation.variational.FORWARD_STEP`);
        default central differences.

    Returns
    -------
    StepResult
    """
    x = as_state(state)
    options = {"record": record, "stance_foot": stance_foot,
               "max_step_time_s": max_step_time_s, "fall_height_m": fall_height_m,
               "sensitivity_rtol": sensitivity_rtol, "forward_step": forward_step}
    s = _setup(walker, foot, rtol, atol, options)
    y0 = _y_from_state(x, s.rigid, walker.leg_length_m)
    xi0 = float(support4(s.fh, s.fc, float(y0[0]))[3])
    ctl = np.array([x[0] - xi0, 0.0, s.fall_height_m])
    acc = _Acc()
    if jacobian:
        acc.sens = _start_sensitivity(s, walker, float(y0[0]), directions)
    start = _full(s, SSP, ctl, y0)
    acc.residual_m = _constraint_max(s, start, ctl, 1)
    st, ev, t_hs, y, _ = _run(s, SSP, ctl, (y0, 0.0), acc)
    if st != itg.ST_EVENT or ev != 0:
        return _fail(s, str(_SSP_FAIL.get(st) if st != itg.ST_EVENT else _SSP_EVENT[ev]), acc)
    return _heel_strike(s, acc, (start, y, t_hs), ctl)


def _start_sensitivity(s: _Setup, walker: Walker, theta_rad: float,
                       directions: ArrayLike | None) -> FloatArray:
    """Return ∂Y/∂z (11, m) at the step's start, or ∂Y/∂z · V (11, k) along ``directions``."""
    sens = start_sensitivity(s.fh, s.fc, theta_rad, free_indices(walker))
    return sens if directions is None else sens @ _directions(directions, sens.shape[1])


def _heel_strike(s: _Setup, acc: _Acc, ssp: tuple[FloatArray, FloatArray, float],
                 ctl: FloatArray) -> StepResult:
    """From the end of single stance: the impact, then double stance or (rigid) the next start."""
    start, y, t_hs = ssp
    pre = _full(s, SSP, ctl, y)
    acc.events.append(Event("heel_strike", t_hs, pre))
    acc.clearance_m = abs(pre[1] + pre[3] * math.cos(pre[2]) - pre[5] * math.cos(pre[4])
                          - float(support4(s.fh, s.fc, -float(pre[4]))[0]))
    if swing_ankle_x_m(pre) <= pre[0]:
        return _fail(s, "wrong_foot", acc)
    acc.impact = imp = heel_strike_impact((s.par, s.fh, s.fc, ctl), pre[:6], pre[6:])
    post = np.concatenate([pre[:6], imp.qdot_plus])
    acc.hs_state = relabel(post)
    if s.rigid:
        if imp.trailing_separation_m_s < -1e-9:
            return _fail(s, "no_toe_off", acc)
        _chain(acc, lambda big_y: _rigid_reset(s, ctl, big_y), extended(y, ctl))
        return _finish(s, acc, (start, post, float(y[8]), t_hs), 0.0)
    _chain(acc, lambda big_y: extended(*_impact_reset(s, ctl, big_y)), extended(y, ctl))
    return _double_stance(s, acc, (start, post, float(y[8]), t_hs), ctl)


def _chain(acc: _Acc, reset: Callable[[FloatArray], FloatArray], big_y: FloatArray) -> None:
    """Compose the sensitivities with a closed-form map between phases (when wanted)."""
    if acc.sens is None:
        return
    acc.sens = directional_jacobian(reset, big_y, acc.sens)
    if acc.sens.shape[0] == 12:
        acc.jacobian, acc.sens = acc.sens, None


def _dsp_start(post: FloatArray, imp: ImpactResult, damper: float, ctl: FloatArray
               ) -> tuple[FloatArray, FloatArray]:
    """Double stance's integrator state and ctl just after the impact."""
    pd = imp.p_dot_plus
    yd = np.array([post[2], post[3], post[4], post[5], pd[0], 0.0, pd[1], 0.0, damper])
    return yd, np.array([ctl[0], imp.swing_ref_m, ctl[2]])


def _impact_reset(s: _Setup, ctl: FloatArray, big_y: FloatArray
                  ) -> tuple[FloatArray, FloatArray]:
    """Heel strike as a map: extended single-stance state → double stance's (y, ctl)."""
    y, c = split(big_y, ctl)
    pre = _full(s, SSP, c, y)
    imp = heel_strike_impact((s.par, s.fh, s.fc, c), pre[:6], pre[6:])
    return _dsp_start(np.concatenate([pre[:6], imp.qdot_plus]), imp, float(y[8]), c)


def _rigid_reset(s: _Setup, ctl: FloatArray, big_y: FloatArray) -> FloatArray:
    """Rigid legs: extended state at heel strike → the next start (relabelled 12-vector)."""
    y, c = split(big_y, ctl)
    pre = _full(s, SSP, c, y)
    imp = heel_strike_impact((s.par, s.fh, s.fc, c), pre[:6], pre[6:])
    return relabel(np.concatenate([pre[:6], imp.qdot_plus]))


def _double_stance(s: _Setup, acc: _Acc, hs: tuple[FloatArray, FloatArray, float, float],
                   ctl: FloatArray) -> StepResult:
    """Compliant legs: double stance from heel strike until the trailing foot unloads."""
    start, post, damper, t_hs = hs
    assert acc.impact is not None
    yd, ctl2 = _dsp_start(post, acc.impact, damper, ctl)
    acc.residual_m = max(acc.residual_m, _constraint_max(s, _full(s, DSP, ctl2, yd), ctl2, 2))
    st, ev, t_to, y2, lam = _run(s, DSP, ctl2, (yd, t_hs), acc)
    if st != itg.ST_EVENT or ev != 0:
        return _fail(s, str(_DSP_FAIL.get(st) if st != itg.ST_EVENT else _DSP_EVENT[ev]), acc)
    end = _full(s, DSP, ctl2, y2)
    acc.residual_m = max(acc.residual_m, _constraint_max(s, end, ctl2, 2))
    acc.events.append(Event("toe_off", t_to, end))
    _chain(acc, lambda big_y: _end_reset(s, ctl2, big_y), extended(y2, ctl2))
    return _finish(s, acc, (start, end, float(y2[8]), t_to), abs(float(lam[1])))


def _end_reset(s: _Setup, ctl: FloatArray, big_y: FloatArray) -> FloatArray:
    """Toe-off as a map: extended double-stance state → the next start (relabelled)."""
    y, c = split(big_y, ctl)
    return relabel(_full(s, DSP, c, y))


def _finish(s: _Setup, acc: _Acc, span: tuple[FloatArray, FloatArray, float, float],
            toe_off_force_n: float) -> StepResult:
    """Energy audit, relabelling and the successful result."""
    start, end, damper, t_end = span
    assert acc.impact is not None
    t0, v0, k0 = energy_k(s.par, start[:6], start[6:])
    t1, v1, k1 = energy_k(s.par, end[:6], end[6:])
    released, stored = v0 - v1, (t1 + k1) - (t0 + k0)
    loss = acc.impact.loss_j
    audit = EnergyAudit(released, stored, damper, loss, released - stored - damper - loss)
    return StepResult(True, None, relabel(end), tuple(acc.events),
                      swing_ankle_x_m(end) - float(start[0]), t_end, audit, acc.residual_m,
                      acc.hs_state, (acc.clearance_m, toe_off_force_n), acc.impact.impulse_n_s,
                      acc.nfev, History.concatenate(acc.hist) if s.record and acc.hist else None,
                      acc.jacobian)
