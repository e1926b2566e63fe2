"""Following the slope map's branches: one direction of `slope_map`, row by row.

Each direction is a job (:class:`BranchJob`): the period-1 chain (tangent prediction, Newton from
the extrapolated DGs, the exact DG of the row) runs in one thread and hands each solved slope
through a queue to a second thread that computes its rows (friction, the period-2 orbits);
see :mod:`dynamics.design.slope_map` for the method.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections import Counter
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from queue import Queue

import numpy as np

from dynamics.analysis.candidates import SPURIOUS
from dynamics.analysis.limit_cycle import LimitCycle, find_limit_cycle
from dynamics.analysis.newton import FloatArray
from dynamics.analysis.search_settings import SearchSettings
from dynamics.analysis.section import Section
from dynamics.design.branch_predictor import (
    BranchPoint,
    predict_jacobian,
    predict_state,
    slope_tangent,
)
from dynamics.design.branch_rows import at_slope, evaluate_row
from dynamics.design.branch_rows import rows_along as _rows_along
from dynamics.design.period_two_branch import Trail
from dynamics.design.slope_map_settings import SlopeMapSettings, rows_rule
from dynamics.design.walk_point import GaitPoint
from dynamics.model.models import Walker
from footdesign import FootProfile

__all__ = ["FOLD_MULTIPLIER", "SPURIOUS_ROW", "BranchJob", "BranchResult", "evaluate_row",
           "follow_branch"]

FOLD_MULTIPLIER = 0.9
"""A branch that ends with a real multiplier above this has reached a fold (λ → +1)."""
SPURIOUS_ROW = f"Newton rejected: {SPURIOUS}"
"""How a row's attempt that converged to an implausible gait fails (`candidates.candidate`)."""


@dataclass
class _Solved:
    """A solved slope of the branch: the limit cycle, and the predictor's record of it.

    The record (:meth:`point`: DG, the slope tangent) is made when a prediction from this
    slope first needs it: the cycle's DG completed off the tangent space
    (`LimitCycle.completion`: n_structural plain steps) and the tangent (one plain step) are
    spent only then, none when the next slope is solved from an earlier map's row. Made
    later or at once, the record is the same bits.

    Attributes
    ----------
    slope_deg : float
        Where.
    cycle : LimitCycle
        The gait there.
    rule : str
        Its DG difference rule.
    section : Section or None
        The slope's section at the rows' rtol (the tangent's map), None when ``known``.
    tangent : bool
        Whether its record still lacks the slope tangent it gets (none for the direction's
        last slope; False once made).
    known : BranchPoint or None
        The record, once made (given for the study slope).
    """

    slope_deg: float
    cycle: LimitCycle
    rule: str = ""
    section: Section | None = None
    tangent: bool = False
    known: BranchPoint | None = None

    def point(self, tally: Counter[str], *, tangent: bool = True) -> BranchPoint:
        """Return the record, making it now if needed (its map calls go to ``tally``).

        ``tangent`` False: the DG only (the point before the trail's last: the predictor
        reads its DG, not its tangent); the tangent then comes with a later call.
        """
        if self.known is None or (tangent and self.known.tangent is None and self.tangent):
            jac = self.known.jacobian if self.known is not None else self._jacobian(tally)
            slope_tangent_: FloatArray | None = None
            if tangent and self.tangent and self.section is not None:
                self.tangent = False  # made once, None when it fails
                slope_tangent_, spent = slope_tangent(self.section, self.cycle.state, jac)
                tally["map calls"] += spent
            self.known = BranchPoint(self.slope_deg, self.cycle.state, jac, slope_tangent_)
        return self.known

    def bare(self) -> BranchPoint:
        """Return the record as far as it is made (its state at least: a trail's older point)."""
        return self.known or BranchPoint(self.slope_deg, self.cycle.state)

    def _jacobian(self, tally: Counter[str]) -> FloatArray | None:
        """Return the cycle's DG, completed now when deferred (`LimitCycle.completion`)."""
        completion = self.cycle.completion
        if completion is None:
            return self.cycle.multipliers.matrix
        jac = completion()
        tally.update(completion.claim())
        return jac


@dataclass(frozen=True)
class BranchJob:
    """One direction of the continuation (a picklable job for ``map_fn``)."""

    walker: Walker
    foot: FootProfile
    start: LimitCycle
    start_point: BranchPoint
    slopes_deg: tuple[float, ...]
    settings: SlopeMapSettings
    search: SearchSettings = field(default_factory=SearchSettings)
    period_two_trail: Trail = ()
    deferred_trail: Callable[[], Trail] | None = None
    """Returns the period-2 trail instead of ``period_two_trail`` when given: called by the
    rows' thread before its first row, so the period-1 chain need not wait for it."""
    warm_rows: tuple[tuple[float, str, FloatArray, str], ...] = ()
    """An earlier map's rows (slope, branch, state (12,), DG rule): a grid slope found there is
    first solved from its state (`_warm_row`; period-2: `PeriodTwoRows`), the prediction's
    route only when that fails."""


@dataclass(frozen=True)
class BranchResult:
    """What one direction gives: its rows, branch events, map calls, CPU seconds and DG steps."""

    points: tuple[GaitPoint, ...]
    events: tuple[str, ...]
    map_calls: int
    seconds: float
    jacobian_calls: int


def follow_branch(job: BranchJob) -> BranchResult:
    """Continue the gait over ``job.slopes_deg`` in order (one direction).

    Two threads: the period-1 continuation (:func:`_period_one_chain`: Newton, the exact DG,
    the tangent) hands each solved slope to :func:`_rows_along`, which computes its rows — the
    friction steps, and the period-2 orbit beside it (:mod:`dynamics.design.period_two_branch`:
    from the previous slope's orbit while it lasts, searched from scratch only at a new flip) —
    while the chain goes on to the next slope. Each thread's work is sequential and depends on
    the other only through the solved slopes, so the result does not depend on the timing.
    """
    t0 = time.perf_counter()
    solved: Queue[tuple[float, LimitCycle, str] | None] = Queue()
    with ThreadPoolExecutor(max_workers=1) as pool:
        rows = pool.submit(_rows_along, job, solved)
        try:
            missing, end, tally = _period_one_chain(job, solved)
        finally:
            solved.put(None)
        found, events, dropped = rows.result()
    points = found + missing
    tally.update(dropped)
    calls = tally["map calls"] + sum(p.map_calls for p in points)
    jac = tally["jacobian calls"] + sum(p.jacobian_calls for p in points)
    return BranchResult(tuple(points), tuple(events + end), calls, time.perf_counter() - t0,
                         jac)


def _period_one_chain(job: BranchJob, out: Queue[tuple[float, LimitCycle, str] | None]
                      ) -> tuple[list[GaitPoint], list[str], Counter[str]]:
    """Continue the period-1 fixed point slope by slope, putting each (slope, cycle) in ``out``.

    Returns the rows of the slopes past the branch's end (not found), the event that says where
    it ended (none when it reached the last slope) and the chain's map calls.
    """
    history = [_Solved(job.start_point.slope_deg, job.start, known=job.start_point)]
    tally: Counter[str] = Counter()
    for i, slope in enumerate(job.slopes_deg):
        solved = _continue_to(job, history, slope, tally)
        if isinstance(solved, str):
            missing = [GaitPoint.missing(s, "period-1") for s in job.slopes_deg[i:]]
            return missing, [_branch_end(history[-1], slope, solved)], tally
        history.append(solved)
        out.put((slope, solved.cycle, solved.rule))
    return [], [], tally


def _continue_to(job: BranchJob, history: list[_Solved], target: float,
                 tally: Counter[str]) -> _Solved | str:
    """Reach ``target`` from the last solved slope, halving the spacing on failure.

    Returns the solved target, or why the last attempt failed. ``tally`` counts the map calls
    (and those with DG) of every attempt, failed ones included. An attempt whose Newton
    converged on the branch (within ``max_jump`` of the prediction) to a gait rejected as
    spurious ends the halving (unless ``halve_past_spurious``): the branch there is no
    plausible gait, and finer halvings only place the branch's end between the rows more
    finely, never a row (measured on seven feet: slope_map.csv identical; on the generator's
    `human_foot` seed 2 three more halvings, 303 map calls, each failing at −0.5° with the
    same step period 2.53 s > 2.48 s; on ``foot_example.csv`` the event's last attempt
    −0.2812° becomes −0.25°).
    """
    why = ""
    for halving in range(job.settings.max_halvings + 1):
        last = history[-1].slope_deg
        slopes = np.linspace(last, target, 2 ** halving + 1)[1:]
        trail = list(history)
        for s in slopes:
            solved = _corrected(job, trail, float(s), tally)
            if isinstance(solved, str):
                why = f"at {s:.4g} deg: {solved}"
                if solved.startswith(SPURIOUS_ROW) and not job.settings.halve_past_spurious:
                    return why
                break
            trail.append(solved)
        else:
            return trail[-1]
    return why


def _corrected(job: BranchJob, trail: Sequence[_Solved], slope: float, tally: Counter[str]
               ) -> _Solved | str:
    """Solve the limit cycle at ``slope`` from the trail's prediction (its record deferred).

    A slope of ``job.warm_rows`` is first solved from its earlier state (`_warm_row`);
    otherwise Newton starts from the tangent prediction with the extrapolated DG
    (:mod:`dynamics.design.branch_predictor`: the trail's last two records, made now:
    `_Solved.point`); a correction farther than ``max_jump`` from the prediction is a jump to
    another branch, rejected before the row's DG step (``find_limit_cycle(..., max_jump=)``).
    The direction's last slope gets no tangent (no slope is predicted from it). On failure:
    why. The calls go to ``tally``.
    """
    walker = at_slope(job.walker, slope)
    warm = _warm_row(job, walker, slope, tally)
    if warm is not None:
        lc, search = warm
    else:
        points = [t.bare() for t in trail[:-2]] + [t.point(tally, tangent=t is trail[-1])
                                                     for t in trail[-2:]]
        jac = predict_jacobian(points, slope)
        guess = predict_state(points, slope)
        search = _row_search(job, rows_rule(job.settings.period_one_search(job.search),
                                            (points[-1].jacobian, jac),
                                            job.settings.forward_above))
        lc = find_limit_cycle(walker, job.foot, guess, settings=search, jacobian=jac,
                              max_jump=job.settings.max_jump,
                              max_failed=job.settings.max_failed_steps, defer_jacobian=True)
        tally.update({"map calls": lc.map_calls, "jacobian calls": lc.jacobian_calls})
    if not lc.found:
        return lc.reason.removeprefix("no plausible period-1 gait: ").removeprefix(
            "from the guess: ")
    return _Solved(slope, lc, search.floquet_differences, Section(walker, job.foot, search.rtol),
                   tangent=slope != job.slopes_deg[-1])


def _row_search(job: BranchJob, search: SearchSettings) -> SearchSettings:
    """Return the row's settings with the map's stall rule (when it sets one)."""
    if job.settings.stall_iterations is None:
        return search
    return dataclasses.replace(search, stall_iterations=job.settings.stall_iterations)


def _warm_row(job: BranchJob, walker: Walker, slope: float, tally: Counter[str]
              ) -> tuple[LimitCycle, SearchSettings] | None:
    """Solve ``slope`` from an earlier map's row there (``job.warm_rows``), if it is still one.

    Newton starts at the row's state with the row's DG rule and may take no step: the earlier
    row's last Newton evaluation was at that state, so on the same foot its residual is again
    within tolerance and the row (its plausibility step, DG and multipliers: the same
    computations at the same state) is the earlier one bit for bit, with one plain step for
    Newton instead of the prediction's three, and the halvings that reached it skipped.
    Returns None (its calls still counted) when the slope has no earlier row or Newton would
    have to move (another foot): the prediction's route then runs as without a warm start.
    ``max_jump`` 0 rejects a Newton that moved before its DG step (`find_limit_cycle`). Its
    one step would start from forward differences (n plain calls), not from the trail's
    extrapolated DG: that DG needs the trail's records (`_Solved.point`), which a warm row
    accepted does not; a stale row costs a few plain calls, never a DG.
    """
    row = next((r for r in job.warm_rows if r[1] == "period-1"
                and math.isclose(r[0], slope, abs_tol=1e-9)), None)
    if row is None:
        return None
    search = dataclasses.replace(job.settings.period_one_search(job.search),
                                 floquet_differences=row[3], max_iterations=1)
    lc = find_limit_cycle(walker, job.foot, row[2], settings=search, max_jump=0.0,
                          max_failed=job.settings.max_failed_steps, defer_jacobian=True)
    tally.update({"map calls": lc.map_calls, "jacobian calls": lc.jacobian_calls})
    return (lc, search) if lc.found and lc.iterations == 0 else None


def _branch_end(last: _Solved, target: float, why: str) -> str:
    """Describe where and how the branch ended: a fold when a real multiplier nears +1.

    ``why``: how the last (most halved) attempt failed (a fall, flight, a spurious gait ...).
    """
    slope, lc = last.slope_deg, last.cycle
    lam = lc.multipliers.nontrivial
    real = lam.real[np.abs(lam.imag) < 1e-9]
    top = float(np.max(real)) if real.size else -math.inf
    kind = "fold" if top > FOLD_MULTIPLIER else "branch ends"
    return (f"{kind} between {slope:.4g} and {target:.4g} deg (largest real multiplier "
            f"{top:.3g} at {slope:.4g} deg; last attempt {why})")
