"""The walks of a gait study: steps from perturbed starts around the fixed point (Fig. 6).

:func:`perturbed_walks` walks ``n_steps`` from each of :func:`starts` (linearised next to the
fixed point: `dynamics.analysis.linear_tail`), :func:`converged` tells a start back at the
fixed point, and :func:`steps_table` and :func:`portrait_table` are the `GaitStudy`'s tables
of them (:mod:`dynamics.analysis.study_runner`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dynamics.analysis.limit_cycle import LimitCycle
from dynamics.analysis.linear_tail import LinearTail
from dynamics.analysis.newton import FloatArray
from dynamics.analysis.section import Section
from dynamics.model.state import PSI, THETA
from dynamics.simulation.results import History

CONVERGED_TOL = 1e-3
"""A start has converged when max |z − z*| / scale ≤ this after the last step."""

PORTRAIT_SAMPLES_PER_STEP = 40
"""Decimation of the within-step histories kept for the phase portraits."""


@dataclass(frozen=True)
class Walk:
    """Steps from one start (:func:`walk`).

    Attributes
    ----------
    states : ndarray, shape (k + 1, 12)
        The state at the start of each completed step, then the last next state.
    portrait : ndarray, shape (m, 4)
        ``step, t_s, leg_angle_rad, leg_rate_rad_s`` of physical leg 0, decimated.
    failure : str
        Empty, or ``"step k: reason"`` for the step that failed.
    linear_steps : int
        How many of the steps were taken from the monodromy next to the fixed point
        (`dynamics.analysis.linear_tail`), not integrated.
    """

    states: FloatArray
    portrait: FloatArray
    failure: str
    linear_steps: int = 0


def perturbed_walks(section: Section, lc: LimitCycle, n_steps: int,
                    n_size_seed: tuple[int, float, int], linear_tol: float | None) -> list[Walk]:
    """Walk ``n_steps`` from each start off the fixed point.

    ``n_size_seed``: how many, the perturbation (a fraction of `Section.scale`) and its seed.
    """
    tail = _tail(section, lc, linear_tol)
    return [walk(section, start, n_steps, tail=tail)
            for start in starts(section, lc.state, *n_size_seed)]


def _tail(section: Section, lc: LimitCycle, tol: float | None) -> LinearTail | None:
    """Return the linearised steps next to the fixed point (None: not asked for, no DG)."""
    matrix = lc.multipliers.matrix
    if tol is None or matrix is None or np.shape(matrix) != (len(section.free),) * 2:
        return None
    return LinearTail(section, lc.state, np.asarray(matrix, dtype=float), tol)


def starts(
    section: Section, state: FloatArray, n: int, size: float, seed: int
) -> list[FloatArray]:
    """``n`` perturbed full states around the fixed point."""
    z = section.restrict(state)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        d = rng.uniform(-1.0, 1.0, z.size)
        out.append(section.lift(z + size * section.scale * d / np.max(np.abs(d))))
    return out


def walk(section: Section, state: FloatArray, n_steps: int, *,
         tail: LinearTail | None = None) -> Walk:
    """Walk up to ``n_steps`` steps from ``state`` (12,), stopping at the first failure.

    Memory is flat in the steps: only the start state of each step (12 floats) and
    :data:`PORTRAIT_SAMPLES_PER_STEP` rows of physical leg 0's phase portrait are kept.
    With ``tail``, a step next to the fixed point is its linearisation (`LinearTail`), with
    the fixed point's own step as its portrait.

    Returns
    -------
    Walk
        ``states`` (k + 1, 12), ``portrait`` (m, 4) = step, t_s, leg_angle_rad,
        leg_rate_rad_s, ``failure`` ("" or "step k: reason") and ``linear_steps``.
    """
    states, portrait, t0, failure, linear = [state], [], 0.0, "", 0
    for k in range(n_steps):
        near = None if tail is None else tail.step(states[-1])
        if near is not None:
            nxt, history, period_s = near
            linear += 1
        else:
            res = section.step(states[-1], record=True)
            if not res.ok or res.history is None:
                failure = f"step {k}: {res.reason}"
                break
            nxt, history, period_s = res.next_state, res.history, res.step_period_s
        portrait.append(_portrait_rows(history, k, t0))
        t0 += period_s
        states.append(np.asarray(nxt, dtype=float))
    rows = np.vstack(portrait) if portrait else np.empty((0, 4))
    return Walk(np.array(states), rows, failure, linear)


def _portrait_rows(history: History, step: int, t0: float) -> FloatArray:
    """``step, t_s, leg_angle_rad, leg_rate_rad_s`` of physical leg 0 within one step."""
    t, q, qd = np.asarray(history.t_s), np.asarray(history.q), np.asarray(history.qdot)
    idx = np.unique(np.linspace(0, t.size - 1, min(t.size, PORTRAIT_SAMPLES_PER_STEP)).astype(int))
    if step % 2 == 0:  # leg 0 is the stance leg: its angle is θ
        angle, rate = q[idx, THETA], qd[idx, THETA]
    else:  # leg 0 swings: its foot angle is −ψ (DESIGN §2)
        angle, rate = -q[idx, PSI], -qd[idx, PSI]
    return np.column_stack([np.full(idx.size, step), t0 + t[idx], angle, rate])


def converged(section: Section, fixed: FloatArray, walk: Walk) -> bool:
    """No failure and the last state within CONVERGED_TOL of the fixed point (scaled)."""
    if walk.failure:
        return False
    err = (section.restrict(walk.states[-1]) - section.restrict(fixed)) / section.scale
    return bool(np.max(np.abs(err)) <= CONVERGED_TOL)


def portrait_table(walks: list[Walk]) -> FloatArray:
    """Rows ``start, step, t_s, leg_angle_rad, leg_rate_rad_s`` of all walks."""
    return np.vstack([np.column_stack([np.full(len(w.portrait), i), w.portrait])
                      for i, w in enumerate(walks)])


def steps_table(walks: list[Walk]) -> FloatArray:
    """Rows ``start, step, state (12)`` of all walks."""
    blocks = [np.column_stack([np.full(len(w.states), i), np.arange(len(w.states)), w.states])
              for i, w in enumerate(walks)]
    return np.vstack(blocks)
