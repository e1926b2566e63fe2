"""Adaptive Dormand–Prince 5(4) with event location, compiled with numba.

Written for the phases of :mod:`dynamics.model.phases` (9-component state, three event functions of
:mod:`dynamics.simulation.events`). Error control on the mixed absolute/relative RMS norm; an event
is bracketed on accepted steps, located on the cubic Hermite interpolant (Illinois iteration), and
the state at the event is then computed by one more *full-order* Runge–Kutta step from the
step's start to the event time, so events inherit the integrator's accuracy rather than the
interpolant's.

:func:`integrate`, the entry point (≈ 98 % of a gait-map step's time, with or without the
variational equations), holds no Python object and releases the GIL (``nogil``): independent
steps run in parallel threads of one process (the slope map's two directions).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from dynamics.model.jit import njit
from dynamics.model.phases import DSP, SSP, Env, rhs
from dynamics.simulation.events import HEEL_STRIKE, N_EVENTS, event_values
from dynamics.simulation.kinks import (
    LANDED_RAD,
    PLAIN_LANDED_RAD,
    node_fraction,
    predicted_landing,
)
from dynamics.simulation.variational import (
    A_TABLEAU,
    E_WEIGHTS,
    first_slope,
    sensitivity_error,
    sensitivity_step,
    step_piece,
)

FloatArray = NDArray[np.float64]

#: Kernel status codes.
ST_EVENT, ST_TIMEOUT, ST_FAILED = 0, 1, 2
NY = 9
REC_COLS = 1 + NY + 4
MAX_STEPS = 200_000

_A, _E = A_TABLEAU, E_WEIGHTS


Segment = tuple[FloatArray, FloatArray, FloatArray, FloatArray, float]
"""An accepted step for interpolation: (y0, y1, f0, f1, h)."""


@njit(cache=True, error_model="numpy")
def _dopri_step(phase: int, env: Env, y: FloatArray, bufs: tuple[FloatArray, FloatArray],
                h: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """One DP5(4) step from y; bufs = (k, stages) with k[0] = f(y).

    Fills k[1:7] and the stage states (7, 9); returns y_new, error, λ(y_new).
    """
    a, e = _A, _E
    k, stages = bufs
    tmp = np.empty(NY)
    lam = np.empty(4)
    stages[0] = y
    for s in range(1, 7):
        for i in range(NY):
            acc = 0.0
            for j in range(s):
                acc += a[s, j] * k[j, i]
            tmp[i] = y[i] + h * acc
        stages[s] = tmp
        rhs(phase, env, tmp, k[s], lam)
    err = np.zeros(NY)
    for i in range(NY):
        for j in range(7):
            err[i] += h * e[j] * k[j, i]
    return tmp, err, lam


@njit(cache=True, error_model="numpy")
def _hermite(seg: Segment, th: float) -> FloatArray:
    """Cubic Hermite interpolant of an accepted step at fraction th."""
    y0, y1, f0, f1, h = seg
    h00 = (1 + 2 * th) * (1 - th) ** 2
    h10 = th * (1 - th) ** 2
    h01 = th * th * (3 - 2 * th)
    h11 = th * th * (th - 1)
    return h00 * y0 + h * h10 * f0 + h01 * y1 + h * h11 * f1


@njit(cache=True, error_model="numpy")
def _g_at(phase: int, env: Env, seg: Segment, th: float, idx: int) -> tuple[float, float]:
    """Event function idx on the interpolant at fraction th, and the heel-strike side condition."""
    yy = _hermite(seg, th)
    dy = np.empty(NY)
    lam = np.empty(4)
    g = np.empty(N_EVENTS)
    rhs(phase, env, yy, dy, lam)
    side = event_values(phase, env, yy, lam, g)
    return g[idx], side


@njit(cache=True, error_model="numpy")
def _locate(phase: int, env: Env, seg: Segment, idx: int, gab: tuple[float, float]
            ) -> tuple[float, float]:
    """Illinois iteration for the root of g_idx on [0, 1] (g(0) > 0 ≥ g(1)): (fraction, side)."""
    ga, gb = gab
    a, b = 0.0, 1.0
    last = 0
    for _ in range(100):
        th = b - gb * (b - a) / (gb - ga)
        if not (a < th < b):
            th = 0.5 * (a + b)
        gt, _side = _g_at(phase, env, seg, th, idx)
        if gt > 0.0:
            a, ga = th, gt
            if last == 1:
                gb *= 0.5
            last = 1
        else:
            b, gb = th, gt
            if last == -1:
                ga *= 0.5
            last = -1
        if b - a < 1e-14 or gt == 0.0:
            break
    _g, side = _g_at(phase, env, seg, b, idx)
    return b, side


@njit(cache=True, error_model="numpy")
def _any_crossing(g0: FloatArray, g1: FloatArray) -> bool:
    """Whether any event function went from > 0 to ≤ 0 over the step."""
    for i in range(N_EVENTS):
        if g0[i] > 0.0 and g1[i] <= 0.0:
            return True
    return False


@njit(cache=True, error_model="numpy")
def _first_event(phase: int, env: Env, seg: Segment, g0: FloatArray, g1: FloatArray
                 ) -> tuple[int, float]:
    """Earliest valid crossing (> 0 to ≤ 0) within the step: (index or −1, fraction)."""
    best, best_th = -1, 2.0
    for i in range(N_EVENTS):
        if g0[i] > 0.0 and g1[i] <= 0.0:
            th, side = _locate(phase, env, seg, i, (g0[i], g1[i]))
            if phase == SSP and i == HEEL_STRIKE and side <= 0.0:
                continue  # the swing foot passes the ground mid-swing: a false crossing
            if th < best_th:
                best, best_th = i, th
    return best, best_th


@njit(cache=True, error_model="numpy")
def _polish(phase: int, env: Env, seg: Segment, bufs: tuple[FloatArray, FloatArray],
            event: tuple[int, float]) -> tuple[float, FloatArray, FloatArray, int]:
    """Full-order state at the event: re-step to it, Newton on the exact event function.

    The slope dg/dθ comes from the interpolant; g itself from a Runge–Kutta step of the
    step's start to the candidate time, so the event residual drops to rounding level.
    Returns (fraction, state, λ, right-hand-side evaluations); bufs = (k, stages), the
    stages left holding the last re-step's (from the step's start to the returned fraction).
    """
    idx, th = event
    y0, h = seg[0], seg[4]
    d = 1e-6
    ga, _s = _g_at(phase, env, seg, min(th + d, 1.0), idx)
    gb, _s = _g_at(phase, env, seg, max(th - d, 0.0), idx)
    slope = (ga - gb) / (min(th + d, 1.0) - max(th - d, 0.0))
    g = np.empty(N_EVENTS)
    nf = 2
    for it in range(4):
        yev, _err, lam = _dopri_step(phase, env, y0, bufs, th * h)
        nf += 6
        event_values(phase, env, yev, lam, g)
        if it == 3 or slope == 0.0 or abs(g[idx]) <= 1e-13 * (1.0 + abs(slope)):
            break
        th = min(1.0, max(0.0, th - g[idx] / slope))
    return th, yev, lam, nf


@njit(cache=True, error_model="numpy")
def _trial(phase: int, env: Env, y: FloatArray, bufs: tuple[FloatArray, FloatArray],
           size: tuple[float, bool]) -> tuple[FloatArray, FloatArray, FloatArray, float, int]:
    """Take a trial step of size h, shortened to land on the first kink of the foot it crosses.

    ``size`` = (h, plain).
    Returns y_new, error, λ(y_new), the size taken and the right-hand-side evaluations
    (:mod:`dynamics.simulation.kinks`: every step then integrates one smooth piece). ``plain``
    (no sensitivities): the step aims at the next kink first (`kinks.predicted_landing`) and
    one within ``PLAIN_LANDED_RAD`` of its end is landed on, so that most landings take one
    Runge–Kutta step instead of a trial and a re-step.
    """
    k = bufs[0]
    h, plain = size
    dsp = phase == DSP
    landed = (PLAIN_LANDED_RAD, PLAIN_LANDED_RAD) if plain else (LANDED_RAD, 0.0)
    if plain:
        h = predicted_landing(dsp, env[1], env[2], (y, k[0]), h)
    ynew, err, lam1 = _dopri_step(phase, env, y, bufs, h)
    if not np.all(np.isfinite(ynew)):
        return ynew, err, lam1, h, 6
    thn = node_fraction(dsp, env[1], env[2], (y, ynew, k[0], k[6], h), landed)
    if thn >= 1.0:
        return ynew, err, lam1, h, 6
    ynew, err, lam1 = _dopri_step(phase, env, y, bufs, thn * h)
    return ynew, err, lam1, thn * h, 12


@njit(cache=True, error_model="numpy")
def _record(rec: FloatArray, n: int, t: float, y: FloatArray, lam: FloatArray) -> int:
    """Append a row (t, y, λ) to the record buffer when there is room; return the new count."""
    if n >= rec.shape[0]:
        return n
    rec[n, 0] = t
    rec[n, 1:1 + NY] = y
    rec[n, 1 + NY:] = lam
    return n + 1


@njit(cache=True, error_model="numpy")
def _error_norm(y: FloatArray, ynew: FloatArray, err: FloatArray, tol: tuple[float, float]
                ) -> float:
    """RMS of the error scaled by atol + rtol max(|y|, |y_new|)."""
    rtol, atol = tol
    en = 0.0
    for i in range(NY):
        sc = atol + rtol * max(abs(y[i]), abs(ynew[i]))
        en += (err[i] / sc) ** 2
    return math.sqrt(en / NY)


@njit(cache=True, error_model="numpy")
def _start(phase: int, env: Env, y: FloatArray, k: FloatArray, g0: FloatArray
           ) -> tuple[int, FloatArray]:
    """Evaluate f and g at the start; return an event already active there (or −1) and λ."""
    lam = np.empty(4)
    rhs(phase, env, y, k[0], lam)
    event_values(phase, env, y, lam, g0)
    for i in range(N_EVENTS):
        if g0[i] <= 0.0 and (phase == DSP or i != HEEL_STRIKE):
            return i, lam
    return -1, lam


Carry = tuple[FloatArray, FloatArray, tuple[int, int]]
"""Sensitivities between steps: S (11, m), K_0 = Df S at the start (11, m) and its piece."""


@njit(cache=True, error_model="numpy")
def _sens_trial(phase: int, env: Env, data: tuple[FloatArray, FloatArray, float], carry: Carry,
                control: tuple[float, float]) -> tuple[FloatArray, float, FloatArray, Carry, int]:
    """Sensitivities over a trial step: S_new, error norm, last slope, carry, rhs evaluations.

    ``control``: the sensitivities' rtol and difference rule (`variational.directional_rhs`).

    The returned carry holds the start's S and the K_0 used (recomputed when the step's piece
    differs from the one K_0 was taken on: Df jumps at a node the previous step landed on).
    The directional differences write into scratch arrays (`variational.workspace`), none
    allocated per difference. (numba's cache keys on this file only: edit it when a kernel it
    calls changes, or its cached code keeps the old callee.)
    """
    stages, k, h = data
    s_mat, k_first, first = carry
    rtol, rule = control
    m = s_mat.shape[1]
    if m == 0:
        return s_mat, 0.0, k_first, carry, 0
    piece = step_piece(phase, env[1], stages)
    per = 1 if rule > 0.0 else 2  # evaluations a direction
    nf = 6 * per * m
    if piece[0] != first[0] or piece[1] != first[1]:
        k_first = first_slope(phase, env, (stages[0], k[0]), s_mat, (piece, rule))
        nf += per * m
    s_new, err, k_last = sensitivity_step(phase, env, (stages, k), (s_mat, h, k_first),
                                          (piece, rule))
    return s_new, sensitivity_error(s_mat, s_new, err, rtol), k_last, (s_mat, k_first, piece), nf


@njit(cache=True, error_model="numpy")
def _next_size(taken: float, h: float, en: float, reject: bool) -> float:
    """Step size after an accepted step (no growth right after a rejection).

    A step shortened to land on a node (taken < h) does not shrink the next one.
    """
    fac = min(5.0, max(0.2, 0.9 * max(en, 1e-10) ** -0.2))
    grown = taken * (min(fac, 1.0) if reject else fac)
    return max(grown, h) if taken < h else grown


@njit(cache=True, error_model="numpy")
def _at_event(phase: int, env: Env, seg: Segment, bufs: tuple[FloatArray, FloatArray],
              crossing: tuple[FloatArray, FloatArray, Carry, tuple[float, float]]
              ) -> tuple[int, float, FloatArray, FloatArray, FloatArray, int]:
    """Locate the first valid event in an accepted step: (index or −1, Δt, y, λ, S, rhs).

    S is propagated over the re-step from the step's start to the event (saltation is the
    caller's).
    """
    g0, g1, carry, control = crossing
    ev, th = _first_event(phase, env, seg, g0, g1)
    if ev < 0:
        return ev, 0.0, seg[1], g1, carry[0], 0
    th, yev, lam, nf = _polish(phase, env, seg, bufs, (ev, th))
    s_ev, _en, _kl, _c, nfs = _sens_trial(phase, env, (bufs[1], bufs[0], th * seg[4]), carry,
                                          control)
    return ev, th * seg[4], yev, lam, s_ev, nf + nfs


@njit(cache=True, error_model="numpy", nogil=True)
def integrate(phase: int, env: Env, y_start: FloatArray,
              ctrl: tuple[float, float, float, float, float, float, float],
              io: tuple[FloatArray, FloatArray]
              ) -> tuple[int, int, float, FloatArray, FloatArray, int, int, FloatArray]:
    """Integrate a phase from t0 until an event, the time-out or a failure.

    Parameters
    ----------
    phase, env, y_start : int, tuple, (9,) ndarray
        SSP or DSP; body vector, foot table, ctl = [x₁, x₂, fall height]; the state at t0.
    ctrl : tuple of float
        (t0 (s), time-out t_max (s), rtol, atol, first step (s), the sensitivities' rtol and
        difference rule: `variational.CENTRAL` or the forward step).
    io : tuple of ndarray
        ``rec`` (cap, 14): accepted steps' (t, y, λ), cap 0 recording nothing; ``sens`` (11, m):
        ∂Y/∂z at t0, m = 0 for none (`variational`; the step control bounds their error too).

    Returns
    -------
    status, event, t, y, lam, n_rec, n_rhs, sens
        Status code (ST_*), event index (−1 if none), end time (s), (9,) state, (4,) forces (N),
        rows written to ``rec``, rhs evaluations, (11, m) sensitivities at t (no saltation).
    """
    (t, t_max, rtol, atol, h, rtol_s, rule), (rec, sens) = ctrl, io
    y, g0, g1 = y_start.copy(), np.empty(N_EVENTS), np.empty(N_EVENTS)
    k, stages = np.empty((7, NY)), np.empty((7, NY))
    ev0, lam = _start(phase, env, y, k, g0)
    nrec, nfev, reject = _record(rec, 0, t, y, lam), 1, False
    carry = (sens.copy(), np.zeros(sens.shape), (-100, -100))
    if ev0 >= 0:
        return ST_EVENT, ev0, t, y, lam, nrec, nfev, carry[0]
    for _ in range(MAX_STEPS):
        if t >= t_max:
            return ST_TIMEOUT, -1, t, y, lam, nrec, nfev, carry[0]
        h = min(h, t_max - t, 0.05)
        ynew, err, lam1, taken, nf = _trial(phase, env, y, (k, stages), (h, sens.shape[1] == 0))
        en, s_new, k_last = _error_norm(y, ynew, err, (rtol, atol)), carry[0], carry[1]
        if en <= 1.0:
            s_new, en_s, k_last, carry, nfs = _sens_trial(phase, env, (stages, k, taken),
                                                          carry, (rtol_s, rule))
            en, nf = max(en, en_s), nf + nfs
        nfev += nf
        if not en <= 1.0:  # also catches NaN
            h, reject = taken * (0.2 if not math.isfinite(en) else max(0.2, 0.9 * en ** -0.2)), True
            if h < 1e-14:
                return ST_FAILED, -1, t, y, lam, nrec, nfev, carry[0]
            continue
        event_values(phase, env, ynew, lam1, g1)
        if _any_crossing(g0, g1):
            seg = (y, ynew, k[0].copy(), k[6].copy(), taken)  # copies: _polish reuses k
            ev, dt, yev, lam, s_ev, nf = _at_event(phase, env, seg, (k, stages),
                                                   (g0, g1, carry, (rtol_s, rule)))
            if ev >= 0:
                nrec = _record(rec, nrec, t + dt, yev, lam)
                return ST_EVENT, ev, t + dt, yev, lam, nrec, nfev + nf, s_ev
        carry = (s_new, k_last, carry[2])
        t, lam, y[:], k[0, :], g0[:] = t + taken, lam1, ynew, k[6], g1
        nrec = _record(rec, nrec, t, y, lam)
        h, reject = _next_size(taken, h, en, reject), False
    return ST_FAILED, -1, t, y, lam, nrec, nfev, carry[0]
