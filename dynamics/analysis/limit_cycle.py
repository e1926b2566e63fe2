"""Period-1 gaits: fixed points of the gait map G (Eq. 23) and their Floquet multipliers.

:func:`find_limit_cycle` solves G(x) = x on the section of :mod:`dynamics.analysis.section` (start
of single stance, x_A1 = 0, free coordinates only), from a guess or — without one — by the
strategy of :mod:`dynamics.analysis.search`. At the fixed point the Jacobian DG on the free
coordinates is recomputed by *central* differences at steps h = rtol^(1/3) and h/2 (relative to
the coordinate scales) and Richardson-extrapolated
(:func:`dynamics.analysis.finite_differences.richardson_jacobian`); its eigenvalues are the Floquet
multipliers, the structural zeros set apart by count (:mod:`dynamics.analysis.floquet`). ``stable``
means every nontrivial |λ| < 1. The result says which strategy found the gait, Newton's final
residual and — where the computed map is noisier than 100·rtol, as on fitted feet — the noise
floor it was accepted at; a failed search's reason lists how every strategy ended. With
``SearchSettings(jacobian="exact")`` Newton and the multipliers use DG from the variational
equations of each step instead (:meth:`dynamics.analysis.section.Section.with_jacobian`).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from dynamics.analysis.candidates import Candidate, candidate, refine, same_point
from dynamics.analysis.limit_cycle_record import HEEL_STRIKE_KEYS, LimitCycle, heel_strike_angles
from dynamics.analysis.newton import FixedPointResult, FloatArray
from dynamics.analysis.polished import polish, polished_start
from dynamics.analysis.search import direct_search, follow, morph_search, slope_search
from dynamics.analysis.search_settings import SearchLog, SearchSettings
from dynamics.analysis.section import Section
from dynamics.errors import DynamicsError
from dynamics.model.models import Walker
from dynamics.model.state import as_state
from footdesign import FootProfile

__all__ = ["HEEL_STRIKE_KEYS", "LimitCycle", "continue_limit_cycle", "find_limit_cycle",
           "heel_strike_angles"]


def find_limit_cycle(
    walker: Walker,
    foot: FootProfile,
    guess: ArrayLike | None = None,
    *,
    settings: SearchSettings | None = None,
    jacobian: ArrayLike | None = None,
    max_jump: float | None = None,
    warm_start: ArrayLike | None = None,
    max_failed: int | None = None,
    defer_jacobian: bool = False,
) -> LimitCycle:
    """Find the period-1 gait of ``walker`` on ``foot`` and its Floquet multipliers.

    Parameters
    ----------
    walker : CompliantBiped or RigidWalker
        The body.
    foot : FootProfile
        Both feet's profile.
    guess : array_like, shape (12,), optional
        A state at the start of single stance near the gait; only its free coordinates are used
        (x_A1, y_A1 and the stance ankle's rates are rebuilt from the rolling constraint).
        Without a guess the strategy of :mod:`dynamics.analysis.search` is used.
    settings : SearchSettings, optional
        Tolerances and which fallbacks to try.
    jacobian : array_like, shape (n_free, n_free), optional
        A DG near the guess (e.g. ``multipliers.matrix`` of the neighbouring slope's cycle):
        Newton from the guess starts from it, Broyden-updated, instead of computing one.
    max_jump : float, optional
        With a guess: a converged Newton farther than this from it (scaled, max over the free
        coordinates) is a jump to another branch, rejected before its checks and DG; Newton
        is abandoned once an iterate is farther out than ``max_jump`` plus its trust radius.
    warm_start : array_like, shape (12,), optional
        Without a guess: an earlier solution's state (a previous run's fixed point, this foot
        or a similar one), Newton's first start (strategy ``"warm start"``); the search runs
        when that gives no plausible gait (the attempt counted in ``attempts``, ``map_calls``).
    max_failed : int, optional
        With a guess: Newton gives up after this many failed trial steps (the slope map's rows).
    defer_jacobian : bool, optional
        With a guess and tangent ``floquet_directions``: the multipliers from the tangent
        directions' DG alone (`dynamics.analysis.tangent.tangent_multipliers`), the full DG
        (its n_structural difference steps) left to ``LimitCycle.completion`` (the slope
        map's rows: only a prediction needs it).

    Returns
    -------
    LimitCycle
        ``found`` False with a ``reason`` when no plausible gait was found (never raises for
        a gait failure).
    """
    opts = settings or SearchSettings()
    t0 = time.perf_counter()
    log = SearchLog()
    section = log.section(walker, foot, opts.rtol)
    found, why = _locate(section, (walker, foot), (guess, warm_start),
                         ((jacobian, max_jump, max_failed), (opts, defer_jacobian)), log)
    if found is None:
        return _not_found(f"no plausible period-1 gait: {why}", log, t0)
    return _finalise(section, found, opts, log, t0)


def _locate(section: Section, body: tuple[Walker, FootProfile],
            starts: tuple[ArrayLike | None, ArrayLike | None],
            near: tuple[tuple[ArrayLike | None, float | None, int | None],
                        tuple[SearchSettings, bool]],
            log: SearchLog) -> tuple[Candidate | None, str]:
    """Return the gait of :func:`find_limit_cycle` before its numbers, or None and why not.

    ``body``: the walker and foot; ``starts``: the guess and the warm start (either None);
    ``near``: :func:`_from_guess`'s ``near`` and ``settings``. From a guess: Newton from it
    (why: the jump); else the warm start, then the search (why: every strategy's outcome).
    """
    opts = near[1][0]
    guess, warm_start = starts
    if guess is not None:
        found, jumped = _from_guess(section, guess, near[0], near[1], log)
        if jumped:
            return None, jumped
    else:
        found = None if warm_start is None else _warm(section, warm_start, opts, log)
        if found is None:
            found = _search(*body, section, opts, log)
    return found, ("" if found is not None else " | ".join(log.outcomes))


def _from_guess(section: Section, guess: ArrayLike,
                near: tuple[ArrayLike | None, float | None, int | None],
                settings: tuple[SearchSettings, bool], log: SearchLog
                ) -> tuple[Candidate | None, str]:
    """Return Newton's gait from a guess, or None and why it jumped ("" when it did not).

    ``near``: a DG near the guess or None, the jump bound, the failed-trial-step budget;
    ``settings``: the search's settings and whether the full DG is deferred (`candidate`'s
    ``defer``).
    """
    opts, defer = settings
    jacobian, max_jump, max_failed = near
    z0 = section.restrict(as_state(guess, what="guess"))
    jac = None if jacobian is None else np.asarray(jacobian, dtype=float)
    far = None if max_jump is None else max_jump + opts.newton().max_step
    # a guess is a continuation's step (the slope map's rows): Newton's point, not polished
    res = polish(section, z0, dataclasses.replace(opts, polish_steps=0), jacobian=jac,
                 max_failed=max_failed, max_distance=far)
    if (jumped := _jump(section, res, z0, max_jump)):
        log.add(f"guess: Newton {res.reason}; {jumped}", res)
        return None, jumped
    found, outcome = candidate(section, res, opts, log, "guess", defer=defer)
    if found is None:
        log.outcome(f"from the guess: Newton {outcome}")
    return found, ""


def _warm(section: Section, warm_start: ArrayLike, opts: SearchSettings, log: SearchLog
          ) -> Candidate | None:
    """Newton from an earlier solution's state, checked like the search's candidates."""
    z0 = section.restrict(as_state(warm_start, what="warm start"))
    res, dg = polished_start(section, z0, opts)
    if res is None:
        res = polish(section, z0, opts, jacobian=dg)
    found, outcome = candidate(section, res, opts, log, "warm start")
    if found is None:
        log.outcome(f"from the warm start: Newton {outcome}")
    return found


def _jump(section: Section, res: FixedPointResult, z0: FloatArray, max_jump: float | None
          ) -> str:
    """Why a converged Newton from ``z0`` is a jump to another branch ("" when it is not)."""
    if max_jump is None or not res.converged:
        return ""
    jump = float(np.max(np.abs(res.x - z0) / section.scale))
    return f"jumped to another branch ({jump:.2g} scaled from the prediction)" if (
        jump > max_jump) else ""


def _not_found(reason: str, log: SearchLog, t0: float) -> LimitCycle:
    """Return the record of a failed search."""
    return LimitCycle(False, reason, np.full(12, np.nan), iterations=log.iterations,
                      map_calls=log.map_calls, attempts=tuple(log.lines),
                      seconds=time.perf_counter() - t0,
                      jacobian_calls=log.tally["jacobian calls"])


def _search(walker: Walker, foot: FootProfile, section: Section, opts: SearchSettings,
            log: SearchLog) -> Candidate | None:
    """Run the direct search, then slope continuation and foot morphing as needed.

    Slope continuation runs when the direct search found nothing (searching further: unless it
    gave a stable gait), foot morphing when nothing was found; the stable candidate wins, else
    the smallest largest |multiplier| (a continuation that lands on the directly found gait
    leaves it to the direct search).
    """
    where = f" at {math.degrees(walker.slope_rad):.3g} deg"
    best = direct_search(section, opts, log, where=where)
    if opts.slope and (best is None or (opts.search_further and not best.multipliers.stable)):
        cand = slope_search(walker, foot, opts, log)
        if cand is not None and best is not None and same_point(cand.z, best.z, section):
            log.add("slope continuation: the same gait as the direct search")
        elif cand is not None and (best is None or _better(cand, best)):
            best = cand
    if opts.morph and best is None:
        best = morph_search(walker, foot, opts, log)
    return best


def _better(a: Candidate, b: Candidate) -> bool:
    """Whether gait ``a`` is closer to stable than gait ``b``."""
    return a.multipliers.max_abs < b.multipliers.max_abs


def _finalise(section: Section, found: Candidate, opts: SearchSettings, log: SearchLog,
              t0: float) -> LimitCycle:
    """Gait numbers and the heel-strike state at the fixed point."""
    found = refine(section, found, opts)
    state = section.lift(found.z)
    length_m, period_s, hs = found.step_length_m, found.step_period_s, found.heel_strike_state
    if not np.all(np.isfinite(hs)):  # a candidate without its step's numbers: take the step
        res = section.step(state)
        length_m, period_s, hs = res.step_length_m, res.step_period_s, res.heel_strike_state
    log.add(f"kept: {found.describe()}, found by {found.strategy}")
    return LimitCycle(
        True, "", state, found.multipliers, length_m, period_s,
        length_m / period_s, heel_strike_angles(hs),
        log.iterations, log.map_calls, tuple(log.lines),
        opts.floquet_step() if not opts.exact else math.nan, time.perf_counter() - t0,
        found.strategy, found.residual, found.noise, log.tally["jacobian calls"], opts.jacobian,
        found.step, found.completion,
    )


def continue_limit_cycle(
    cycle: LimitCycle,
    family: Callable[[float], tuple[Walker, FootProfile]],
    start: float,
    end: float,
    *,
    settings: SearchSettings | None = None,
) -> LimitCycle:
    """Follow a found gait while one scalar parameter changes (secant continuation).

    Parameters
    ----------
    cycle : LimitCycle
        A found gait of ``family(start)``.
    family : callable
        p -> (walker, foot): e.g. ``lambda a: (replace(w, slope_rad=a), foot)``, a leg
        stiffness, or ``lambda s: (w, morph_foot(circle, target, s))``.
    start, end : float
        The parameter's values at ``cycle`` and where the gait is wanted.
    settings : SearchSettings, optional
        Tolerances.

    Returns
    -------
    LimitCycle
        The gait at ``end`` (``found`` False with the reason when the branch breaks: a fold,
        the walker falling, a jump to another branch).
    """
    opts = settings or SearchSettings()
    t0, log = time.perf_counter(), SearchLog()

    def make(p: float) -> Section:
        return log.section(*family(p), opts.rtol)

    if not cycle.found:
        raise DynamicsError("continue_limit_cycle needs a found cycle to start from")
    cand = follow(make, make(start).restrict(cycle.state), (start, end), settings=opts,
                  log=log, label="parameter")
    if cand is None:
        return _not_found("continuation failed: " + " | ".join(log.outcomes), log, t0)
    return _finalise(make(end), dataclasses.replace(cand, strategy="parameter continuation"),
                     opts, log, t0)
