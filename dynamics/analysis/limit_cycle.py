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
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from dynamics.analysis.candidates import Candidate, candidate, refine, same_point
from dynamics.analysis.floquet import FloquetMultipliers
from dynamics.analysis.newton import FixedPointResult, FloatArray
from dynamics.analysis.polished import polish, polished_start
from dynamics.analysis.search import direct_search, follow, morph_search, slope_search
from dynamics.analysis.search_settings import SearchLog, SearchSettings
from dynamics.analysis.section import Section
from dynamics.analysis.tangent import DeferredJacobian
from dynamics.errors import DynamicsError
from dynamics.model.models import Walker
from dynamics.model.state import PSI, STATE_NAMES, THETA, as_state
from dynamics.simulation.step import StepResult
from footdesign import FootProfile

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
    if guess is not None:
        found, jumped = _from_guess(section, guess, (jacobian, max_jump, max_failed),
                                    (opts, defer_jacobian), log)
        if jumped:
            return _not_found(f"no plausible period-1 gait: {jumped}", log, t0)
    else:
        found = None if warm_start is None else _warm(section, warm_start, opts, log)
        if found is None:
            found = _search(walker, foot, section, opts, log)
    if found is None:
        return _not_found("no plausible period-1 gait: " + " | ".join(log.outcomes), log, t0)
    return _finalise(section, found, opts, log, t0)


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
