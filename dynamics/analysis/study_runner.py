"""The gait study of Sec. IV: limit cycle, convergence from perturbed starts, forces, slip.

:func:`study_gait` finds the period-1 gait (:func:`dynamics.find_limit_cycle`), walks
``n_steps`` steps from ``n_starts`` perturbed starts around it (Fig. 6: a start *converged*
when its last state is back within ``CONVERGED_TOL`` of the fixed point in the section's scaled
norm, after no failed step), records the ground reaction forces over ``n_force_steps`` steps from
the fixed point (Fig. 7) and checks them against the friction coefficient (Sec. IV.C). When the
period-1 gait is flip-unstable (a real multiplier below −1) it also looks for a period-2 gait
nearby (:func:`dynamics.analysis.period_two.find_period_two`). The result is the frozen
:class:`dynamics.analysis.study_artifact.GaitStudy`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from dynamics.analysis.friction import FrictionReport, friction_report
from dynamics.analysis.limit_cycle import LimitCycle, find_limit_cycle
from dynamics.analysis.linear_tail import LINEAR_TOL
from dynamics.analysis.newton import FloatArray
from dynamics.analysis.period_two import find_period_two
from dynamics.analysis.search import SearchSettings
from dynamics.analysis.section import Section
from dynamics.analysis.study_artifact import GaitStudy
from dynamics.analysis.study_walks import (  # noqa: F401 (re-exported: imported from here)
    CONVERGED_TOL,
    PORTRAIT_SAMPLES_PER_STEP,
    Walk,
    walk,
)
from dynamics.analysis.study_walks import converged as _converged
from dynamics.analysis.study_walks import perturbed_walks as _perturbed_walks
from dynamics.analysis.study_walks import portrait_table as _portrait_table
from dynamics.analysis.study_walks import starts as _starts  # noqa: F401 (tests import it here)
from dynamics.analysis.study_walks import steps_table as _steps_table
from dynamics.model.models import Walker
from dynamics.simulation.simulate import simulate
from footdesign import FootProfile


def study_gait(
    walker: Walker,
    foot: FootProfile,
    *,
    friction_coefficient: float = 0.5,
    friction_normal_fraction: float = 0.05,
    n_starts: int = 4,
    n_steps: int = 100,
    n_force_steps: int = 5,
    perturbation: float = 0.1,
    seed: int = 0,
    period_two: bool = True,
    cycle: LimitCycle | None = None,
    settings: SearchSettings | None = None,
    progress: Callable[[str], None] | None = None,
    linear_tol: float | None = LINEAR_TOL,
    period_two_start: FloatArray | None = None,
) -> GaitStudy:
    """Study the passive gait of ``walker`` on ``foot`` (Sec. IV.B–C, Figs. 6–7).

    Parameters
    ----------
    walker, foot
        The body and its feet.
    friction_coefficient, friction_normal_fraction : float
        μ of the slip check, over the stance carrying at least this fraction of the peak load.
    n_starts, n_steps, n_force_steps, perturbation, seed : int, int, int, float, int
        Perturbed starts, steps simulated from each, steps with forces from the fixed point;
        each start's offset (a fraction of `Section.scale`) and its direction's seed.
    period_two : bool
        Look for a period-2 gait (beside the walks) when the period-1 gait is flip-unstable.
    cycle, settings : LimitCycle, SearchSettings, optional
        A limit cycle already found (skips the search); the search's and steps' tolerances.
    progress : callable, optional
        Called with a one-line message after each stage.
    linear_tol : float or None
        Steps this close (scaled) to the fixed point come from its DG (`linear_tail`); None: none.
    period_two_start : ndarray, shape (12,), optional
        An earlier period-2 orbit's first state, where the period-2 search's Newton starts
        first (`find_period_two(..., warm_start=)`; the gait stage: the previous run's).

    Returns
    -------
    GaitStudy
        Also when no gait is found (``found`` False, with the reason).
    """
    opts, say = settings or SearchSettings(), progress or (lambda _msg: None)
    lc = cycle if cycle is not None else find_limit_cycle(walker, foot, settings=opts)
    say(f"limit cycle: {'found' if lc.found else 'not found'} in {lc.seconds:.2f} s")
    if not lc.found:
        return _not_found(lc, friction_coefficient)
    return _studied(Section(walker, foot, opts.rtol), lc, opts, say,
                    friction=(friction_coefficient, friction_normal_fraction, n_force_steps),
                    starts=(n_starts, n_steps, perturbation, seed, linear_tol),
                    period_two=(period_two, period_two_start))


def _studied(section: Section, lc: LimitCycle, opts: SearchSettings,
             say: Callable[[str], None], *, friction: tuple[float, float, int],
             starts: tuple[int, int, float, int, float | None],
             period_two: tuple[bool, FloatArray | None]) -> GaitStudy:
    """Return the study of a found limit cycle: its walks, forces and period-2 gait.

    Parameters
    ----------
    section : Section
        The gait map of `study_gait`'s walker and foot at the search's rtol.
    lc : LimitCycle
        The found period-1 gait.
    opts : SearchSettings
        The search's and steps' tolerances.
    say : callable
        Called with a one-line message after each stage.
    friction : (float, float, int)
        μ, the loaded-stance fraction and the steps with forces (`study_gait`).
    starts : (int, int, float, int, float or None)
        ``n_starts, n_steps, perturbation, seed, linear_tol`` of `study_gait`.
    period_two : (bool, ndarray (12,) or None)
        Whether to look for a period-2 gait, and where its Newton starts first.
    """
    n_starts, n_steps, perturbation, seed, linear_tol = starts
    mu, n_force_steps = friction[:2], friction[2]
    walker, foot = section.walker, section.foot
    with ThreadPoolExecutor(max_workers=1) as pool:
        orbit = pool.submit(_period_two, Section(walker, foot, opts.rtol), lc, opts, *period_two)
        walks = _perturbed_walks(section, lc, n_steps, (n_starts, perturbation, seed), linear_tol)
        converged = sum(_converged(section, lc.state, w) for w in walks)
        say(f"perturbed starts: {converged} of {n_starts} converged over {n_steps} steps")
        rep, forces, impulse_ratio = _friction(section, lc.state, n_force_steps, mu)
        say(f"forces: max |F_T/F_N| = {rep.max_ratio:.3f} (mu = {mu[0]})")
        record, matrix, message = orbit.result()
    if message:
        say(message)
    return _found(lc, walks, converged, rep, forces=forces, impulse_ratio=impulse_ratio,
                  period_two=record, period_two_matrix=matrix)


def _friction(section: Section, state: FloatArray, n_steps: int, mu_fraction: tuple[float, float]
              ) -> tuple[FrictionReport, FloatArray, float]:
    """Return the friction report, the force table and the impulse ratio over the steps."""
    t_s, force_n, impulse_ratio = _forces(section, state, n_steps)
    rep = friction_report(force_n, friction_coefficient=mu_fraction[0], t_s=t_s,
                          normal_fraction=mu_fraction[1])
    return rep, _force_table(t_s, force_n, rep.ratio), impulse_ratio


def _period_two(section: Section, lc: LimitCycle, opts: SearchSettings, wanted: bool,
                warm_start: FloatArray | None = None
                ) -> tuple[dict[str, object], FloatArray | None, str]:
    """Return the period-2 search's record, its D(G∘G) at the orbit's first state, and news.

    ({}, None, "") when not ``wanted`` or ``lc`` is not flip-unstable; the matrix is None when
    no orbit was found. ``section`` is the search's own (it runs in a thread beside the
    walks: the gait stage's slope map waits for its record, and a section's memo and tally
    are not shared across threads); the record is the one of a search after the walks.
    ``warm_start``: an earlier orbit's first state, tried first.
    """
    if not wanted or not lc.multipliers.has_flip:
        return {}, None, ""
    found = find_period_two(section, lc.state, settings=opts, jacobian=lc.multipliers.matrix,
                            warm_start=warm_start)
    news = (f"period-2 gait: {'found' if found.found else 'not found'}"
            + (f", max |multiplier| {found.multipliers.max_abs:.3g}" if found.found else ""))
    return found.record(), found.multipliers.matrix if found.found else None, news


def _found(lc: LimitCycle, walks: list[Walk], converged: int, rep: FrictionReport, *,
           forces: FloatArray, impulse_ratio: float, period_two: dict[str, object],
           period_two_matrix: FloatArray | None = None) -> GaitStudy:
    """Assemble the study of a found gait."""
    return GaitStudy(
        found=True, stable=lc.stable, reason="", fixed_point=lc.state,
        multipliers=lc.multipliers.nontrivial, structural_multipliers=lc.multipliers.structural,
        step_length_m=lc.step_length_m, step_period_s=lc.step_period_s, speed_m_s=lc.speed_m_s,
        heel_strike=lc.heel_strike, max_friction_ratio=rep.max_ratio,
        friction_coefficient=rep.friction_coefficient,
        friction_normal_threshold_n=rep.normal_threshold_n, slips=rep.slips,
        slip_onset_normal_n=rep.slip_onset_normal_n, slip_onset_t_s=rep.slip_onset_t_s,
        converged=converged, starts=len(walks), steps=_steps_table(walks),
        portrait=_portrait_table(walks), forces=forces, search=_search_record(lc, walks),
        max_impulse_ratio=impulse_ratio, period_two=period_two,
        period_two_matrix=period_two_matrix,
    )


def _not_found(lc: LimitCycle, mu: float) -> GaitStudy:
    """Build the study of a walker without a gait: only the reason and the search record."""
    return GaitStudy(
        found=False, stable=False, reason=lc.reason, fixed_point=np.full(12, np.nan),
        multipliers=np.empty(0, complex), structural_multipliers=np.empty(0, complex),
        step_length_m=math.nan, step_period_s=math.nan, speed_m_s=math.nan, heel_strike={},
        max_friction_ratio=math.nan, friction_coefficient=mu,
        friction_normal_threshold_n=math.nan, slips=False, converged=0, starts=0,
        search=_search_record(lc, []),
    )


def _search_record(lc: LimitCycle, walks: list[Walk]) -> dict[str, object]:
    """Return the JSON-ready record of how the gait was found and how the starts ended."""
    return {"strategy": lc.strategy, "residual": lc.residual, "map_noise": lc.noise,
            "attempts": list(lc.attempts), "iterations": lc.iterations,
            "map_calls": lc.map_calls, "jacobian_calls": lc.jacobian_calls,
            "jacobian": lc.jacobian, "seconds": lc.seconds, "fd_step": lc.fd_step,
            "start_failures": [w.failure for w in walks],
            "linear_steps": [w.linear_steps for w in walks]}


def _forces(section: Section, state: FloatArray, n_steps: int
            ) -> tuple[FloatArray, FloatArray, float]:
    """Time (n,), ground reactions (n, 2 physical feet, [T, N]) and the max impulse ratio."""
    sim = simulate(section.walker, section.foot, state, n_steps, record=True, rtol=section.rtol)
    imp = np.array([s.impulse_n_s for s in sim.steps if s.ok]).reshape(-1, 4)
    ratio = float(np.max(np.abs(imp[:, 2] / imp[:, 3]))) if len(imp) else math.nan
    if sim.history is None:
        return np.empty(0), np.empty((0, 2, 2)), ratio
    return (np.asarray(sim.history.t_s, dtype=float),
            np.asarray(sim.history.force_n, dtype=float), ratio)


def _force_table(t_s: FloatArray, force_n: FloatArray, ratio: FloatArray) -> FloatArray:
    """Rows ``t_s, foot, normal_N, tangential_N, ratio`` for both feet, time-sorted."""
    rows = [np.column_stack([t_s, np.full(len(t_s), i), force_n[:, i, 1], force_n[:, i, 0],
                             ratio[:, i]]) for i in (0, 1)]
    table = np.vstack(rows) if len(t_s) else np.empty((0, 5))
    return table[np.lexsort((table[:, 1], table[:, 0]))]
