"""Newton's fixed points on a section, checked for plausibility, with their multipliers.

A fixed point is plausible when its step takes less than ``max_period`` pendulum half-periods
π√(L/g), its step length lies between 5 % and 150 % of the leg length, and the swing leg
reverses at most twice before it strikes (:data:`MAX_SWING_REVERSALS`): spurious fixed points
are very long, slow steps in which the swing leg oscillates (DESIGN §4).
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from dataclasses import dataclass

import numpy as np

from dynamics.analysis.finite_differences import FloatArray, fd_jacobian, richardson_jacobian
from dynamics.analysis.floquet import FloquetMultipliers, floquet_multipliers
from dynamics.analysis.newton import FixedPointResult
from dynamics.analysis.polished import recorded_at
from dynamics.analysis.search_settings import SearchLog, SearchSettings
from dynamics.analysis.section import Section
from dynamics.analysis.tangent import (
    DeferredJacobian,
    deferred_completion,
    step_jacobian,
    tangent_jacobian,
    tangent_multipliers,
    tangent_step,
)
from dynamics.model.state import PSI
from dynamics.simulation.step import StepResult

MAX_SWING_REVERSALS = 2
"""A swing leg may start backward (still rolling at toe-off), swing forward, and retract before
it strikes: two reversals of ψ̇. More means it oscillated within the step (a spurious gait)."""
SPURIOUS = "spurious"
"""How a plausibility verdict rejecting a converged gait begins (the slope map ends a branch's
halving on it: `dynamics.design.branch_follow`)."""


@dataclass(frozen=True)
class Candidate:
    """A plausible fixed point on the free coordinates.

    Attributes
    ----------
    z : ndarray, shape (n_free,)
        The fixed point.
    multipliers : FloquetMultipliers
        Its Floquet multipliers.
    residual, noise : float
        Newton's final scaled residual and the map's measured noise floor (NaN if unmeasured).
    step_length_m, step_period_s : float
        Of its step.
    strategy : str
        Which part of the search found it.
    heel_strike_state : ndarray, shape (12,)
        ``StepResult.heel_strike_state`` of its step (NaN when unknown).
    refined : bool
        Whether ``multipliers`` come from the final DG (Richardson or exact); False for the
        forward-difference estimate that ranks the direct search's candidates (:func:`refine`).
    step : StepResult or None
        The recorded step from ``z`` that :func:`plausibility` took (in memory: the friction
        ratio of a slope-map row starts from it instead of taking it again).
    completion : DeferredJacobian or None
        With ``candidate(..., defer=True)`` on the tangent route: the full DG at ``z``,
        computed when first asked for (``multipliers.matrix`` is None then).
    """

    z: FloatArray
    multipliers: FloquetMultipliers
    residual: float = math.nan
    noise: float = math.nan
    step_length_m: float = math.nan
    step_period_s: float = math.nan
    strategy: str = ""
    heel_strike_state: FloatArray = dataclasses.field(
        default_factory=lambda: np.full(12, np.nan))
    refined: bool = True
    step: StepResult | None = dataclasses.field(default=None, compare=False, repr=False)
    completion: DeferredJacobian | None = dataclasses.field(default=None, compare=False,
                                                            repr=False)

    def describe(self) -> str:
        """One-line summary: largest |multiplier|, step length and period."""
        return (f"gait with max |multiplier| {self.multipliers.max_abs:.4g}, step "
                f"{self.step_length_m:.3f} m in {self.step_period_s:.3f} s")



def plausibility(section: Section, z: FloatArray, settings: SearchSettings
                 ) -> tuple[str, StepResult]:
    """Check the fixed point ``z``'s step (module docstring).

    Returns
    -------
    verdict : str
        Empty when ``z`` is a plausible walking gait, else why not.
    step : StepResult
        Its recorded step.
    """
    res = section.step(section.lift(z), record=True)
    return step_verdict(section, res, settings), res


def step_verdict(section: Section, res: StepResult, settings: SearchSettings,
                 numbers: StepResult | None = None) -> str:
    """Why a recorded step from a fixed point is not a plausible gait ("" when it is).

    The checks of :func:`plausibility` on a step already taken (``record=True``; a step that
    also integrated DG records the same phases, to the integrator's tolerance). ``numbers``:
    a plain step from the same point whose period and length are checked instead (the step
    Newton ended with, :meth:`Section.last_step`: the same floats as a recorded one).
    """
    if not res.ok or res.history is None:
        return f"its step fails ({res.reason})"
    verdict = numbers_verdict(section, numbers if numbers is not None else res, settings)
    if verdict:
        return verdict
    rate = res.history.qdot[res.history.phase == "ssp", PSI]
    reversals = int(np.count_nonzero(np.diff(np.sign(rate[np.abs(rate) > 1e-9])) != 0))
    if reversals > MAX_SWING_REVERSALS:
        return f"{SPURIOUS}: the swing leg reverses {reversals} times before heel strike"
    return ""


def numbers_verdict(section: Section, res: StepResult, settings: SearchSettings) -> str:
    """Return the checks of :func:`step_verdict` that need no record: period and length."""
    if not res.ok:
        return f"its step fails ({res.reason})"
    w = section.walker
    period_max = settings.max_period * math.pi * math.sqrt(w.leg_length_m / w.gravity_m_s2)
    if res.step_period_s > period_max:
        return f"{SPURIOUS}: step period {res.step_period_s:.3g} s > {period_max:.3g} s"
    if not 0.05 * w.leg_length_m <= res.step_length_m <= 1.5 * w.leg_length_m:
        return f"{SPURIOUS}: step length {res.step_length_m:.3g} m"
    return ""


def floquet_at(section: Section, z: FloatArray, step: float) -> FloquetMultipliers | None:
    """Multipliers at the fixed point ``z`` from a Richardson-extrapolated central DG."""
    jac, _, _ = richardson_jacobian(section, z, step=step, scale=section.scale)
    return None if jac is None else floquet_multipliers(jac, n_structural=section.n_structural)


def multipliers_at(section: Section, res: FixedPointResult, settings: SearchSettings
                   ) -> FloquetMultipliers | None:
    """Multipliers at Newton's fixed point: its exact DG, else Richardson differences.

    The polished point's exact DG (:func:`polish`), else the exact DG with ``floquet =
    "exact"`` (the default) or an exact ``jacobian``; Richardson
    with ``jacobian = "fd"`` and ``floquet = "richardson"``.
    """
    if (settings.every_step_dg or res.jacobian_exact) and res.jacobian is not None:
        return floquet_multipliers(res.jacobian, n_structural=section.n_structural)
    if settings.exact_floquet:
        out = _tangent_route(section, res.x, settings)
        out = out or section.with_jacobian(res.x)
        return None if out is None else floquet_multipliers(
            out[1], n_structural=section.n_structural)
    return floquet_at(section, res.x, settings.floquet_step())


def _tangent_route(section: Section, z: FloatArray, settings: SearchSettings
                   ) -> tuple[FloatArray, FloatArray] | None:
    """G and DG from the tangent directions (``floquet_directions``), None for ``"all"``."""
    if settings.floquet_directions == "tangent":
        return tangent_jacobian(section, z, settings.newton().fd_step, settings.forward_step)
    return None


def refine(section: Section, cand: Candidate, settings: SearchSettings) -> Candidate:
    """Return ``cand`` with its multipliers from the final DG (a no-op when already refined)."""
    if cand.refined:
        return cand
    res = FixedPointResult(cand.z, True, cand.residual, 0, 0, "converged")
    fm = multipliers_at(section, res, settings)
    return cand if fm is None else dataclasses.replace(cand, multipliers=fm, refined=True)


def _quick_multipliers(section: Section, z: FloatArray, settings: SearchSettings
                       ) -> FloquetMultipliers | None:
    """Multipliers from a forward-difference DG at √rtol (n + 1 calls; ~1e-4 on a smooth map)."""
    jac, _ = fd_jacobian(section, z, step=settings.newton().fd_step, scale=section.scale)
    return None if jac is None else floquet_multipliers(jac, n_structural=section.n_structural)


def candidate(section: Section, res: FixedPointResult, settings: SearchSettings,
              log: SearchLog, label: str, *, quick: bool = False, defer: bool = False
              ) -> tuple[Candidate | None, str]:
    """Check a Newton result: converged, plausible, multipliers computable.

    ``quick`` (finite-difference DG only): rank by a forward-difference DG, 4× cheaper than
    the Richardson one; the kept gait is :func:`refine`-d. ``defer`` (the tangent route): the
    multipliers from DG V alone, the full DG left to ``Candidate.completion``.

    Returns
    -------
    candidate : Candidate or None
        The gait (``strategy`` = ``label``), or None.
    outcome : str
        A short account of how the attempt ended (for the search's summary).
    """
    if not res.converged:
        outcome = no_convergence(section, res)
        log.add(f"{label}: Newton {outcome}", res)
        return None, outcome
    quick = quick and not settings.exact
    numbers = section.last_step(res.x)
    known: StepResult | None = None
    completion: DeferredJacobian | None = None
    if _one_step(settings) and not quick:
        verdict, step, fm, completion = _tangent_checked(section, res.x, settings, numbers,
                                                         defer)
    else:
        known = recorded_at(section, res.x)  # the polish's last step: DG and a record
        verdict, step = plausibility(section, res.x, settings) if known is None else (
            step_verdict(section, known, settings), known)
        fm = None if verdict else (_quick_multipliers(section, res.x, settings) if quick
                                   else multipliers_at(section, res, settings))
    if fm is None and not verdict:
        verdict = "the Floquet Jacobian fails"
    # the polish's recorded DG step, when there is one, gives the numbers: a cold search's
    # polished point was never evaluated plainly, a warm start's was (Newton's zero iterations),
    # and the two steps' lengths differ at the integrator's tolerance (~1e-10)
    num = known if known is not None and known.ok else (
        numbers if numbers is not None and numbers.ok else step)
    cand = None if fm is None else Candidate(res.x, fm, res.residual, res.noise,
                                             num.step_length_m, num.step_period_s, label,
                                             num.heel_strike_state, not quick, step,
                                             completion)
    outcome = cand.describe() if cand is not None else f"rejected: {verdict}"
    log.add(f"{label}: Newton {res.reason} in {res.iterations} iterations; {outcome}", res)
    return cand, outcome


def _one_step(settings: SearchSettings) -> bool:
    """Whether a fixed point's check and multipliers come from one step (the tangent route)."""
    return settings.tangent_floquet and settings.exact_floquet and not settings.every_step_dg


def _tangent_checked(section: Section, z: FloatArray, settings: SearchSettings,
                     numbers: StepResult | None, defer: bool = False
                     ) -> tuple[str, StepResult, FloquetMultipliers | None,
                                DeferredJacobian | None]:
    """Plausibility and multipliers at the fixed point ``z`` from one recorded step with DG.

    The tangent route (``floquet_directions = "tangent"``, the slope map's rows): the step of
    :func:`dynamics.analysis.tangent.tangent_step`, recorded, is both the plausibility check
    (its swing leg's reversals) and DG V (completed off T by forward differences), instead of a
    recorded plain step and then a DG step from the same point. ``numbers``: the plain step
    Newton ended with at ``z`` (:meth:`Section.last_step`), whose period and length are checked
    first: a spurious gait is rejected without the DG step. Returns the verdict, the recorded
    step (the friction ratio starts from it), the multipliers (None when rejected) and, with
    ``defer``, the full DG to come: the multipliers are then those of DG V alone
    (:func:`dynamics.analysis.tangent.tangent_multipliers`), the columns off T (n_structural
    plain steps) computed only when asked for (the next slope-map row's prediction).
    """
    if numbers is not None and (verdict := numbers_verdict(section, numbers, settings)):
        return verdict, numbers, None, None
    taken = tangent_step(section, z, settings.forward_step, record=True)
    verdict = step_verdict(section, taken[0], settings, numbers)
    if verdict:
        return verdict, taken[0], None, None
    fd_step = settings.newton().fd_step
    if not defer:
        out = step_jacobian(section, z, taken, fd_step) or section.with_jacobian(z)
    elif (dg_v := section.free_jacobian(taken[0])) is not None:
        return ("", taken[0], tangent_multipliers(section, dg_v[1], taken[1][0]),
                deferred_completion(section, z, taken, fd_step))
    else:  # the step's DG failed: the full DG step, as the eager route falls back to
        out = section.with_jacobian(z)
    fm = None if out is None else floquet_multipliers(out[1], n_structural=section.n_structural)
    return "", taken[0], fm, None


def no_convergence(section: Section, res: FixedPointResult) -> str:
    """Why Newton did not converge, with its residual and how its trial steps failed."""
    failed = count_phrase(section.failures)
    return (f"no convergence ({res.reason}; residual {res.residual:.2g} after "
            f"{res.iterations} iterations" + (f"; failed trial steps: {failed}" if failed else "")
            + ")")


def count_phrase(counter: Counter[str]) -> str:
    """``"flight 3, fell 1"`` from a Counter, most common first."""
    return ", ".join(f"{k} {v}" for k, v in counter.most_common())


def same_point(a: FloatArray, b: FloatArray, section: Section) -> bool:
    """Whether two fixed points coincide (scaled distance below 1e-3, far above their noise)."""
    return bool(np.max(np.abs((a - b) / section.scale)) < 1e-3)
