"""Finding the physically meaningful period-1 gait without a guess (DESIGN §4).

Fixed-point searches on the gait map are sensitive to the initial guess and have spurious
solutions (very long, slow steps in which the swing leg oscillates before it strikes). The
strategy has three parts, each returning only *plausible* fixed points
(:mod:`dynamics.analysis.candidates`):

1. **Direct.** The 48 seeds of :mod:`dynamics.analysis.seeds` are walked ``warmup_steps`` steps
   through the map; Newton (:mod:`dynamics.analysis.newton`) starts from the walks that
   completed every step, then those whose rates changed least over a step (their energy
   balance), each from its iterate that moved least (its trust radius growing, stale Broyden
   directions refreshed early: ``SearchSettings.start_trust_growth``, ``start_stale_trials``;
   a converged point polished with the exact DG, :mod:`dynamics.analysis.newton_polish`); a
   stable fixed point, or one reached
   twice, ends the attempts and the least unstable of the distinct plausible fixed points
   found is kept.
2. **Slope.** The direct search on a shallower slope (``slope_start_fraction`` of it), where
   the seeds agree on one gait, then natural-parameter continuation
   (:mod:`dynamics.analysis.continuation`) in the slope back to the walker's.
3. **Foot morphing.** The direct search on the target's reference circle (the circle whose
   support function fits the foot's best over its rolling range, :func:`reference_circle`),
   then continuation in the morphing fraction s: 0 → 1 with
   :func:`dynamics.analysis.morph.morph_foot`.

Unless the direct search gives a stable gait the slope continuation runs too, and the stable
candidate, else the least unstable one (smallest largest |multiplier|), is returned: the gait
a passive walker exhibits, or comes closest to. Foot morphing runs when nothing was found.
Every attempt and its multipliers are logged, and each strategy's outcome is summarised
(:attr:`SearchLog.outcomes`): how many seeds walked and how the others failed, how each Newton
start ended (no convergence with its residual, rejected and why, or the gait found), and how a
continuation ended.

On fitted feet the computed map is noisy (:mod:`dynamics.analysis.map_noise`): Newton's tolerance
rises to a few times the measured noise floor, and the continuation's steps are corrected likewise.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import numpy as np

from dynamics.analysis.candidates import (
    Candidate,
    candidate,
    count_phrase,
    floquet_at,
    no_convergence,
    plausibility,
    same_point,
)
from dynamics.analysis.continuation import StepControl, continue_branch
from dynamics.analysis.finite_differences import FloatArray
from dynamics.analysis.morph import morph_foot
from dynamics.analysis.newton import FixedPointResult
from dynamics.analysis.polished import polish
from dynamics.analysis.search_settings import CONTINUATION_TOL, SearchLog, SearchSettings
from dynamics.analysis.section import Section
from dynamics.analysis.seeds import Walk, walk_seeds
from dynamics.model.models import Walker
from footdesign import FootProfile

__all__ = ["CONTINUATION_TOL", "Candidate", "SearchLog", "SearchSettings", "candidate",
           "direct_search", "floquet_at", "follow", "morph_search", "plausibility", "polish",
           "reference_circle", "slope_search"]


def direct_search(section: Section, settings: SearchSettings, log: SearchLog, *,
                  where: str = "") -> Candidate | None:
    """Seeds → warm-up → Newton; the first plausible gait (or, searching further, the best).

    Seeds are walked ``warmup_steps`` steps in order until ``ranked_walks`` of them complete
    a step (with ``search_further``: every seed is walked); Newton starts from up to
    ``newton_starts`` of those walks, the best energy balance first (least change of the
    rates over a step, :mod:`dynamics.analysis.seeds`), until the first plausible gait
    (``search_further``: a stable fixed point, or a second start landing on a fixed point
    already found — its basin under Newton is then the dominant one — the least unstable
    kept). ``where`` names the walker and foot in the log.
    """
    start = len(log.lines)
    lazy = None if settings.search_further else settings.ranked_walks
    walks, failures, _ = walk_seeds(section, settings.warmup_steps, enough=lazy)
    found, outcomes = _newton_over(section, walks, settings, log, where)
    failed = f" (first-step failures: {count_phrase(failures)})" if failures else ""
    head = f"direct search{where}: {len(walks)} of {len(walks) + sum(failures.values())} seeds " \
           f"complete a step{failed}"
    log.lines.insert(start, head)  # the block's first line: how all the seeds walked fared
    log.outcome(head + "; Newton " + ("; ".join(outcomes) if outcomes else "not started"))
    return min(found, key=lambda c: c.multipliers.max_abs) if found else None


def _newton_over(section: Section, walks: list[Walk], settings: SearchSettings, log: SearchLog,
                 where: str) -> tuple[list[Candidate], list[str]]:
    """Newton from up to ``newton_starts`` walks; the plausible gaits and each start's outcome."""
    found: list[Candidate] = []
    outcomes: list[str] = []
    further = settings.search_further
    for walk in walks[:settings.newton_starts]:
        label = f"direct seed {walk.seed} ({walk.steps} warm-up steps){where}"
        res = polish(section, walk.z, settings, max_failed=settings.start_failures, far=True)
        cand, outcome = candidate(section, res, settings, log, label, quick=further)
        outcomes.append(f"seed {walk.seed}: {outcome}")
        if cand is not None and any(same_point(cand.z, c.z, section) for c in found):
            log.add(f"{label}: the same fixed point as an earlier start; search ends")
            break
        if cand is not None:
            found.append(dataclasses.replace(cand, strategy=f"direct search{where}"))
        if cand is not None and (cand.multipliers.stable or not further):
            break
    return found, outcomes


def follow(
    make_section: Callable[[float], Section], z0: FloatArray, span: tuple[float, float], *,
    settings: SearchSettings, log: SearchLog, label: str,
) -> Candidate | None:
    """Continuation of the fixed point in a scalar parameter from ``start`` to ``end``.

    Intermediate points are corrected to ``CONTINUATION_TOL`` (or the map's noise floor) only,
    each starting from the previous point's (Broyden-updated) Jacobian; the end point is
    polished to full accuracy.
    """
    memory: dict[str, FloatArray | None] = {"jacobian": None}
    failed: list[str] = []

    def solve(p: float, guess: FloatArray) -> FixedPointResult:
        section = make_section(p)
        res = polish(section, guess, settings, tol=CONTINUATION_TOL, jacobian=memory["jacobian"])
        if res.converged:
            memory["jacobian"] = res.jacobian
        else:
            failed.append(f"at {p:.4g}: {no_convergence(section, res)}")
        return res

    start, end = span
    width = abs(end - start)
    if width == 0.0:
        final = make_section(end)
        return _ending(final, polish(final, z0, settings), settings, log, f"{label} (no change)")
    control = StepControl(initial_step=width / 8, min_step=width / 512, max_step=width / 3)
    out = continue_branch(solve, z0, start, end, control=control, scale=make_section(end).scale)
    what = f"{label} continuation: {out.reason} after {len(out.points)} points " \
           f"({out.attempts} corrections)"
    log.add(what)
    if not out.completed or out.last is None:
        log.outcome(what + (f"; last failed correction {failed[-1]}" if failed else ""))
        return None
    final = make_section(end)
    res = polish(final, out.last.solution, settings, jacobian=memory["jacobian"])
    return _ending(final, res, settings, log, f"{label} end")


def _ending(section: Section, res: FixedPointResult, settings: SearchSettings, log: SearchLog,
            label: str) -> Candidate | None:
    """Check a continuation's end point and record how the continuation ended."""
    cand, outcome = candidate(section, res, settings, log, label)
    log.outcome(f"{label}: {outcome}")
    return cand


def reference_circle(foot: FootProfile) -> FootProfile:
    """Return the circle whose support function fits ``foot``'s best over its rolling range.

    h(γ) ≈ r + c_x sin γ − c_y cos γ is linear in the radius r and the centre c (CS-2), so the
    circle is a least-squares fit of h at 200 angles of ``foot.roll_range_rad``; r is clipped
    to 1 cm … 1 m, and a clipped circle gets the centre that fits best at that radius (keeping
    the centre of the unclipped fit could put the whole circle above the ankle: a 0.8 m foot
    from a wrong ``--px-per-m`` fitted r = 1.5 m). A foot without a rolling range (a point
    foot) gets its osculating circle at γ = 0 (equal h, h′, h″ there). Unlike the osculating
    circle, the fit does not depend on the local wiggles of a fitted curvature (ρ(0) of a
    fitted foot can be near 0).
    """
    lo, hi = foot.roll_range_rad
    if hi - lo < 1e-3:
        h, dh, d2h = foot.support_scalar(0.0)
        rho = min(max(h + d2h, 0.01), 1.0)
        return FootProfile.circle(rho, (dh, rho - h))
    gamma = np.linspace(lo, hi, 200)
    basis = np.column_stack([np.ones_like(gamma), np.sin(gamma), -np.cos(gamma)])
    h = foot.support(gamma)[0]
    (r_fit, cx, cy), *_ = np.linalg.lstsq(basis, h, rcond=None)
    r = min(max(float(r_fit), 0.01), 1.0)
    if r != r_fit:  # h − r = c_x sin γ − c_y cos γ at the clipped radius
        (cx, cy), *_ = np.linalg.lstsq(basis[:, 1:], h - r, rcond=None)
    return FootProfile.circle(r, (float(cx), float(cy)))


def morph_search(walker: Walker, foot: FootProfile, settings: SearchSettings,
                 log: SearchLog) -> Candidate | None:
    """Direct search on the reference circle, then continuation of the foot shape to ``foot``."""
    circle = reference_circle(foot)
    radius = float(circle.table.rho_m[len(circle.table.rho_m) // 2])
    gamma = np.linspace(*foot.roll_range_rad, 50)
    if np.max(np.abs(circle.support(gamma)[0] - foot.support(gamma)[0])) < 1e-6:
        log.add("foot-morph: the foot is its own reference circle; nothing to morph")
        return None
    where = f" on the reference circle (radius {radius:.3f} m)"
    c0 = direct_search(log.section(walker, circle, settings.rtol), settings, log, where=where)
    if c0 is None:
        return None

    def make(s: float) -> Section:
        return log.section(walker, morph_foot(circle, foot, s), settings.rtol)

    cand = follow(make, c0.z, (0.0, 1.0), settings=settings, log=log, label="foot-morph")
    return None if cand is None else dataclasses.replace(  # its step was on the morphed foot
        cand, strategy=f"foot-morph continuation from the reference circle ({radius:.3f} m)",
        step=None)


def slope_search(walker: Walker, foot: FootProfile, settings: SearchSettings,
                 log: SearchLog) -> Candidate | None:
    """Direct search on a shallower slope, then continuation in the slope."""
    start = walker.slope_rad * settings.slope_start_fraction
    if walker.slope_rad >= 0.0:
        log.add("slope: the walker is not going downhill; no slope continuation")
        log.outcome("slope: the walker is not going downhill; no slope continuation")
        return None
    c0 = direct_search(log.section(dataclasses.replace(walker, slope_rad=start), foot,
                                   settings.rtol), settings, log,
                       where=f" at {math.degrees(start):.3g} deg")
    if c0 is None:
        return None

    def make(a: float) -> Section:
        return log.section(dataclasses.replace(walker, slope_rad=a), foot, settings.rtol)

    cand = follow(make, c0.z, (start, walker.slope_rad), settings=settings, log=log,
                  label="slope")
    return None if cand is None else dataclasses.replace(
        cand, strategy=f"slope continuation from {math.degrees(start):.3g} deg")
